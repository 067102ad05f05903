// stochspec._stochspec: the suite's device pipelines for Python (docs/python.md). Everything here calls the functions
// the CLI verbs call (`points`, `spectrum`, `analyze`, `measure`, `integrate`, `render`), with the same validation
// and the same numbers; this file only converts arrays and exceptions. python/stochspec/__init__.py wraps the
// results into Spectrum and Integration objects.
#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <charconv>
#include <cstring>
#include <string>
#include <vector>

#include "app/commands.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/scope_exit.h"
#include "integrate/convergence.h"
#include "integrate/gpu_integrate.h"
#include "integrate/integrands.h"
#include "integrate/integrate_experiment.h"
#include "io/experiment.h"
#include "io/file_kind.h"
#include "io/image_files.h"
#include "io/manifest.h"
#include "io/points_file.h"
#include "io/spectrum_files.h"
#include "io/toml_fields.h"
#include "measures/measures.h"
#include "render/gpu_render.h"
#include "render/sheet.h"
#include "samplers/gpu_samplers.h"
#include "shard/state_file.h"
#include "spectrum/check.h"
#include "theory/jitter_theory.h"

namespace py = pybind11;

namespace stochspec {
namespace {

PyObject* deviceError = nullptr;  // stochspec.DeviceError, a RuntimeError: Exit::noDevice

// One context on the device `device` names ("" automatic, an index or a name substring: the CLI's --device), the
// validation layer on with STOCHSPEC_VALIDATION=1 as in the CLI; a run it complains about is an error, as there.
template <class Body>
auto onDevice(const std::string& device, Body&& body) {
  if (device == "all" || device.find(',') != std::string::npos)
    throw Error(Exit::usage, "device: one device per call from Python (got '" + device + "')");
  vk::Context ctx;
  vk::createContext(ctx, {device, false, {}, {}});
  ScopeExit destroy([&ctx] { vk::destroyContext(ctx); });
  auto result = body(ctx);
  if (ctx.validationMessages > 0)
    throw Error(Exit::internal, std::to_string(ctx.validationMessages.load()) + " Vulkan validation message(s)");
  return result;
}

// Called between batches of realizations, without the GIL: takes it to run Python's signal handlers, so that
// Ctrl-C ends the run with KeyboardInterrupt after the batch in flight (the device work is freed on the way out).
void checkSignals(int, int) {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

std::string shortest(double v) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return ec == std::errc() ? std::string(text, end) : "?";
}

// An (n, 2) or (m, n, 2) array of coordinates in [0, 1) (any real dtype, any strides) → the fixed point the device
// reads, u = floor(x·2³²), as the point-file readers convert (io/points_file.h); `wrap` as `analyze --wrap`.
PointSet toPointSet(const py::handle& object, bool wrap) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!a) throw py::type_error("points: expected an array of shape (n, 2) or (m, n, 2) of real numbers");
  const bool one = a.ndim() == 2;
  if (!(one || a.ndim() == 3) || a.shape(a.ndim() - 1) != 2)
    throw py::value_error(
        "points: expected shape (n, 2) or (m, n, 2), got " +
        py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))).cast<std::string>());
  const long long m = one ? 1 : a.shape(0), n = one ? a.shape(0) : a.shape(1);
  checked(kPointsBound, n, "points: n");
  checked(kRealizationsBound, m, "points: m");
  checkPointsInMemory("points", n, m);
  PointSet set;
  set.n = int(n);
  set.realizations = int(m);
  set.xy.resize(2 * std::size_t(n) * std::size_t(m));
  const double* x = a.data();
  const WrapPolicy policy = wrap ? WrapPolicy::wrap : WrapPolicy::reject;
  for (std::size_t i = 0; i < set.xy.size(); ++i) {
    const std::optional<std::uint32_t> u = unitToFixed(x[i], policy);
    if (!u) {
      const std::size_t point = i / 2;
      const std::string where = "points[" + (one ? "" : std::to_string(point / std::size_t(n)) + ", ") +
                                std::to_string(point % std::size_t(n)) + ", " + std::to_string(i % 2) + "]";
      const std::string why = std::isnan(x[i])   ? "NaN coordinate"
                              : std::isinf(x[i]) ? "infinite coordinate"
                                                 : "coordinate outside [0, 1) (wrap=True takes coordinates modulo 1)";
      throw py::value_error(where + " = " + shortest(x[i]) + ": " + why);
    }
    set.xy[i] = *u;
  }
  return set;
}

py::array_t<double> grid(const std::vector<double>& values, int k) {
  py::array_t<double> a({k, k});
  std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(double));
  return a;
}

// The statistics as numpy arrays and the radial rows under the radial CSV's column names (io/spectrum_files.h).
py::dict statsDict(const SpectrumStats& s, RingBinning rings, const std::vector<CsvColumn>& extra) {
  py::dict d;
  py::array_t<std::complex<double>> mean({s.k, s.k});
  auto* out = mean.mutable_data();
  for (std::size_t i = 0; i < s.meanRe.size(); ++i) out[i] = {s.meanRe[i], s.meanIm[i]};
  d["k"] = s.k;
  d["n"] = s.n;
  d["realizations"] = s.realizations;
  d["mean"] = mean;
  d["amplitude"] = grid(s.amplitude, s.k);
  d["periodogram"] = grid(s.periodogram, s.k);
  d["variance"] = grid(s.variance, s.k);
  const std::vector<RadialRow> rows = radialAverage(s, rings);
  const auto rowCount = py::ssize_t(rows.size());
  py::array_t<std::int64_t> radius(rowCount), count(rowCount);
  py::array_t<double> periodogram(rowCount), amplitude(rowCount), variance(rowCount), anisotropy(rowCount);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    radius.mutable_data()[i] = rows[i].radius;
    count.mutable_data()[i] = rows[i].count;
    periodogram.mutable_data()[i] = rows[i].periodogram;
    amplitude.mutable_data()[i] = rows[i].amplitude;
    variance.mutable_data()[i] = rows[i].variance;
    anisotropy.mutable_data()[i] = rows[i].anisotropyDb;
  }
  py::dict radial;
  radial["radius"] = radius;
  radial["count"] = count;
  radial["periodogram"] = periodogram;
  radial["amplitude"] = amplitude;
  radial["variance"] = variance;
  radial["anisotropy_db"] = anisotropy;
  for (const CsvColumn& c : extra)
    radial[py::str(c.name)] = py::array_t<double>(py::ssize_t(c.values.size()), c.values.data());
  d["radial"] = radial;
  d["rings"] = ringBinningName(rings);
  return d;
}

// What computed the result, as the CLI's manifest records it (the fields a Python call has).
nlohmann::json manifestJson(const vk::Context& ctx, const char* originKey, nlohmann::json origin,
                            const SpectrumOptions& options, RingBinning rings, const SpectrumResult& r,
                            const CheckResult& check) {
  const double ms = r.spectrumMs();
  nlohmann::json fields = {{originKey, std::move(origin)},
                           {"config",
                            {{"k", options.k},
                             {"realizations", options.realizations},
                             {"batch", r.batch},
                             {"precision", precisionName(options.precision)},
                             {"rings", ringBinningName(rings)}}},
                           {"timings",
                            {{"gpu_ms", r.gpuMs},
                             {"spectrum_ms", ms},
                             {"spectrum_ms_per_realization", ms / options.realizations},
                             {"wall_ms", r.wallMs},
                             {"source", ctx.timestamps ? "timestamps" : "unavailable"}}},
                           {"check", checkResultJson(check)}};
  nlohmann::json manifest = provenanceJson(&ctx.info, fields);
  manifest["command"] = "python: stochspec.spectrum";
  return manifest;
}

py::list devices() {
  std::vector<vk::DeviceInfo> list;
  {
    py::gil_scoped_release release;
    list = vk::listDevices();
  }
  py::list out;
  for (const auto& d : list) {
    py::dict e;
    e["index"] = d.index;
    e["name"] = d.name;
    e["type"] = d.type;
    e["driver"] = d.driver;
    e["driver_info"] = d.driverInfo;
    e["api"] = d.api;
    e["float64"] = d.float64;
    e["int64"] = d.int64;
    e["usable"] = d.usable();
    out.append(e);
  }
  return out;
}

// `stochspec points`: the sampler stage's points, u·2⁻³² exactly, shape (m, n, 2).
py::array_t<double> points(const std::string& key, long long n, long long m, long long seed,
                           const std::string& device) {
  SamplerRun run;
  run.spec = parseSamplerKey(key);
  validatePointCount(run.spec, n);
  checked(kRealizationsBound, m, "m");
  checkPointsInMemory("points", n, m);
  run.n = int(n);
  run.seed = std::uint32_t(checked(kSeedBound, seed, "seed"));
  PointSet set;
  {
    py::gil_scoped_release release;
    set = onDevice(device, [&](vk::Context& ctx) { return samplePoints(ctx, run, int(m)); });
  }
  py::array_t<double> a({py::ssize_t(m), py::ssize_t(n), py::ssize_t(2)});
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < set.xy.size(); ++i) out[i] = toUnit(set.xy[i]);
  return a;
}

SpectrumOptions spectrumOptions(long long k, long long m, const std::string& precision, long long batch) {
  validateGrid(k, m);
  SpectrumOptions options;
  options.k = int(k);
  options.realizations = int(m);
  options.precision = parsePrecision(precision);
  options.batch = int(checked({"the batch", 0, kRealizationsBound.hi}, batch, "batch"));
  options.progress = checkSignals;
  return options;
}

// `stochspec spectrum` (one device, one part): computeSpectrum, the parts merged into an empty state and finalized
// as runSpectrumJob does, checked against the CPU twin.
py::dict spectrumOfSampler(const std::string& key, long long n, long long m, long long k, const std::string& precision,
                           long long seed, const std::string& rings, long long batch, const std::string& device) {
  SamplerRun run;
  const RingBinning binning = parseRingBinning(rings);
  run.spec = parseSamplerKey(key);
  validatePointCount(run.spec, n);
  SpectrumOptions options = spectrumOptions(k, m, precision, batch);
  run.n = int(n);
  run.seed = std::uint32_t(checked(kSeedBound, seed, "seed"));
  SpectrumResult whole;
  nlohmann::json manifest;
  {
    py::gil_scoped_release release;
    onDevice(device, [&](vk::Context& ctx) {
      SpectrumResult r = computeSpectrum(ctx, run, options);
      whole.state = {options.k, 0, std::vector<double>(4 * Accumulator::elements(options.k), 0.0)};
      mergeInto(whole.state, r.state);
      whole.points = std::move(r.points);
      whole.gpuMs = r.gpuMs;
      whole.batch = r.batch;
      whole.wallMs = r.wallMs;
      whole.stats = finalizeAccumulator(whole.state, run.n);
      const CheckResult check = checkAgainstCpu(run, options, whole);
      manifest = manifestJson(ctx, "sampler", samplerJson(run), options, binning, whole, check);
      manifest["label"] = run.spec.key;
      return 0;
    });
  }
  py::dict d = statsDict(whole.stats, binning, radialTheoryColumns(run.spec, run.n, options.k));
  d["manifest"] = manifest.dump();
  return d;
}

// `stochspec analyze` on an array: computeSpectrumOfPoints, checked at the same seeded frequencies.
py::dict spectrumOfPoints(const py::handle& array, long long k, const std::string& precision, const std::string& rings,
                          long long batch, bool wrap, const std::string& device) {
  const RingBinning binning = parseRingBinning(rings);
  validateGrid(k, 1);
  const PointSet set = toPointSet(array, wrap);
  SpectrumOptions options = spectrumOptions(k, set.realizations, precision, batch);
  SpectrumResult result;
  nlohmann::json manifest;
  {
    py::gil_scoped_release release;
    onDevice(device, [&](vk::Context& ctx) {
      result = computeSpectrumOfPoints(ctx, set, options);
      const CheckResult check = checkStatistics(set, 1, options.k, result.stats);
      const nlohmann::json origin = {{"array", true},
                                     {"n", set.n},
                                     {"realizations", set.realizations},
                                     {"wrap", wrap},
                                     {"fixed_point", std::string("u = floor(x 2^32); coordinates outside [0, 1) ") +
                                                         (wrap ? "taken modulo 1" : "rejected")}};
      manifest = manifestJson(ctx, "input", origin, options, binning, result, check);
      manifest["label"] = "points";
      return 0;
    });
  }
  py::dict d = statsDict(result.stats, binning, {});
  d["manifest"] = manifest.dump();
  return d;
}

py::array_t<float> imageArray(const Image& img) {
  py::array_t<float> a({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(3)});
  std::memcpy(a.mutable_data(), img.rgb.data(), img.rgb.size() * sizeof(float));
  return a;
}

// <stem>.exr as written: a render's R, G, B (float32, (H, W, 3)) or a spectrum's channels (float32, widened).
py::object loadExr(const std::string& path) {
  bool rgb = false;
  try {
    const Imf::InputFile in(path.c_str());
    rgb = in.header().channels().findChannel("R") != nullptr;
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::input, "cannot read " + path + ": " + e.what());
  }
  if (rgb) return imageArray(readImageExr(path));
  return statsDict(readSpectrumExr(path), RingBinning::centred, {});
}

// A shard, checkpoint or run state (docs/shards.md): the fp64 statistics of its realizations, finalized as merge
// finalizes them.
py::dict loadState(const std::string& path, const std::string& rings) {
  const RingBinning binning = parseRingBinning(rings);
  const StateFile f = readStateFile(path);
  if (f.payload != kWelfordGrid)
    throw Error(Exit::input, path + ": an integrate shard (its " + f.payload +
                                 " are merged by `stochspec merge`), not a spectrum's state");
  const auto n = f.manifest.value("config", nlohmann::json::object()).value("n", 0);
  if (n < 1) throw Error(Exit::input, path + ": the state's manifest names no N (config.n)");
  py::dict d = statsDict(finalizeAccumulator(f.state, n), binning, {});
  d["manifest"] = f.manifest.dump();
  return d;
}

py::array_t<double> vector(const std::vector<double>& values) {
  return py::array_t<double>(py::ssize_t(values.size()), values.data());
}

// `analyze --measures` on an array: the pair pass on the device, then the measures (host/measures/measures.h).
py::dict measuresOfPoints(const py::handle& array, const std::string& which, long long bins, bool wrap,
                          const std::string& device) {
  const PointSet set = toPointSet(array, wrap);
  MeasureOptions options;
  options.measures = parseMeasures(which);
  options.bins = int(checked({"the bins", 1, int(gpu::kMeasureMaxBins)}, bins, "bins"));
  options.progress = [](double) { checkSignals(0, 0); };
  validateMeasureOptions(options, set.n);
  MeasuresResult r;
  {
    py::gil_scoped_release release;
    r = onDevice(device, [&](vk::Context& ctx) { return computeMeasures(ctx, set, options); });
  }
  py::dict d;
  if (options.measures & kPcfMeasure) {
    std::vector<double> centre(r.pcf.g.size());
    for (std::size_t b = 0; b < centre.size(); ++b) centre[b] = (r.pcf.rLow[b] + r.pcf.rHigh[b]) / 2;
    d["r"] = vector(centre);
    d["r_low"] = vector(r.pcf.rLow);
    d["r_high"] = vector(r.pcf.rHigh);
    d["g"] = vector(r.pcf.g);
    d["g_sd"] = vector(r.pcf.gSd);
  }
  if (options.measures & kDiscrepancyMeasure)
    for (DiscrepancyKind k : kDiscrepancyKinds) d[discrepancyName(k)] = vector(r.discrepancy[std::size_t(k)]);
  if (options.measures & kMinDistanceMeasure) {
    d["min_distance"] = vector(r.minDistance);
    d["relative_radius"] = vector(r.relativeRadius);
  }
  return d;
}

// `stochspec integrate -s KEY --integrand I -n N -m M --instances C --seed S`: the estimates of Integrator (or of
// its CPU twin on the device's points, `twin`), validated as the integrate loader validates a file, and the
// summary its CSV row holds.
py::dict integrate(const std::string& key, const std::string& integrand, long long n, long long m, long long instances,
                   long long seed, bool twin, const std::string& device) {
  IntegrateExperiment c;
  c.name = "integrate";
  c.strategies = {key};
  c.integrands = {parseIntegrandFamily(integrand)};
  c.ns = {int(checked(kPointsBound, n, "n"))};
  c.m = int(checked(kVarianceRealizationsBound, m, "m"));
  c.instances = int(checked(kInstancesBound, instances, "instances"));
  c.seed = std::uint32_t(checked(kSeedBound, seed, "seed"));
  validateIntegrateExperiment(c);
  if (twin) checkPointsInMemory("the twin's points", n, instances * m);
  const SamplerRun run = validatedRun(key, c.ns[0], c.seed);
  std::vector<Integrand> functions;
  for (int i = 0; i < c.instances; ++i)
    functions.push_back(makeIntegrand(c.integrands[0], c.seed, std::uint32_t(i), c.params));
  std::vector<double> estimates, references;
  for (const Integrand& f : functions) references.push_back(f.reference);
  nlohmann::json manifest;
  {
    py::gil_scoped_release release;
    onDevice(device, [&](vk::Context& ctx) {
      double gpuMs = 0;
      if (twin) {
        estimates = estimateOnCpu(samplePoints(ctx, run, c.instances * c.m), 0, c.m, functions);
      } else {
        Integrator integrator(ctx);
        estimates = std::move(integrator.estimate(run, c.m, {functions}, 0, -1, checkSignals)[0]);
        gpuMs = integrator.gpuMs();
      }
      manifest = provenanceJson(
          &ctx.info, {{"sampler", samplerJson(run)},
                      {"config",
                       {{"integrand", integrandName(c.integrands[0])},
                        {"n", c.ns[0]},
                        {"realizations_per_instance", c.m},
                        {"instances", c.instances},
                        {"seed", c.seed},
                        {"zone_k", c.params.zoneK},
                        {"estimator", twin ? "CPU twin (fp64) on the device's points" : "device (evaluate.comp)"}}},
                      {"timings", {{"device_submissions_ms", gpuMs}}}});
      manifest["command"] = "python: stochspec.integrate";
      return 0;
    });
  }
  const EstimateSummary e = summarizeEstimates(estimates, c.m, references);
  py::dict summary;
  summary["rel_error"] = e.relError;
  summary["rel_error_se"] = e.relErrorSe;
  summary["rel_variance"] = e.relVariance;
  summary["rel_variance_log_se"] = e.relVarianceLogSe;
  summary["mean_error"] = e.meanError;
  summary["mean_error_se"] = e.meanErrorSe;
  py::array_t<double> table({py::ssize_t(c.instances), py::ssize_t(c.m)});
  std::memcpy(table.mutable_data(), estimates.data(), estimates.size() * sizeof(double));
  py::dict d;
  d["key"] = run.spec.key;
  d["integrand"] = integrandName(c.integrands[0]);
  d["n"] = c.ns[0];
  d["seed"] = c.seed;
  d["estimates"] = table;
  d["references"] = vector(references);
  d["summary"] = summary;
  d["manifest"] = manifest.dump();
  return d;
}

// `stochspec render SCENE -s KEY --spp S --seed X [--domain NAME=KEY]… [--effect NAME=on|off]…`: the image the
// CLI writes to <stem>.exr (float32, (H, W, 3)), and its check against the CPU twin on 8×8 pixels.
py::dict render(const std::string& file, const std::string& key, long long spp, long long seed,
                const std::map<std::string, std::string>& domains, const std::map<std::string, bool>& effects,
                const std::string& device) {
  const toml::table root = parseExperimentFile(file, "scene");
  requireVerb(file, root, "render");
  if (isSheet(root))
    throw Error(Exit::usage, file + " is a render sheet; stochspec.render takes a scene (its [sheet] names one)");
  const Scene scene = loadScene(file);
  RenderRequest request;
  request.strategy = key;
  request.spp = int(checked(kSppBound, spp, "spp"));
  request.seed = std::uint32_t(checked(kSeedBound, seed, "seed"));
  request.domainStrategies = domains;
  for (const auto& [name, on] : effects) request.forced[parseEffect(name)] = on;
  const RenderSetup setup = makeSetup(scene, request);
  GpuRender out;
  TwinComparison check;
  {
    py::gil_scoped_release release;
    onDevice(device, [&](vk::Context& ctx) {
      out = renderOnGpu(ctx, setup);
      check = compareWithTwin(setup, out.image, 8);
      return 0;
    });
  }
  py::dict d;
  d["image"] = imageArray(out.image);
  d["check"] = py::dict(py::arg("pixels") = check.pixels, py::arg("edge_flips") = check.flips,
                        py::arg("mismatches") = check.mismatches, py::arg("max_abs_diff") = check.maxDiff,
                        py::arg("passed") = check.passed());
  return d;
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const Error& e) {
    PyObject* type = PyExc_RuntimeError;
    switch (e.code()) {
      case Exit::usage:
        type = PyExc_ValueError;
        break;
      case Exit::input:
      case Exit::output:
        type = PyExc_OSError;
        break;
      case Exit::noDevice:
        type = deviceError;
        break;
      default:
        break;
    }
    PyErr_SetString(type, e.what());
  }
}

}  // namespace
}  // namespace stochspec

PYBIND11_MODULE(_stochspec, m) {
  using namespace stochspec;
  m.doc() = "stochspec's device pipelines (the stochspec package wraps these; docs/python.md)";
  deviceError = PyErr_NewException("stochspec.DeviceError", PyExc_RuntimeError, nullptr);
  m.attr("DeviceError") = py::handle(deviceError);
  py::register_exception_translator(translate);
  m.attr("version") = STOCHSPEC_VERSION;
  m.attr("commit") = kGitCommit;
  std::vector<std::string> precisions;
  for (Precision p : kPrecisions) precisions.emplace_back(precisionName(p));
  m.attr("precisions") = precisions;
  std::vector<std::string> integrands, effects;
  for (int f = 0; f <= int(IntegrandFamily::gauss); ++f) integrands.push_back(integrandName(IntegrandFamily(f)));
  for (int e = 0; e < kEffects; ++e) effects.emplace_back(effectName(Effect(e)));
  m.attr("integrands") = integrands;
  m.attr("effects") = effects;
  m.def("devices", &devices);
  m.def("points", &points, py::arg("key"), py::arg("n"), py::arg("m"), py::arg("seed"), py::arg("device"));
  m.def("spectrum_of_sampler", &spectrumOfSampler, py::arg("key"), py::arg("n"), py::arg("m"), py::arg("k"),
        py::arg("precision"), py::arg("seed"), py::arg("rings"), py::arg("batch"), py::arg("device"));
  m.def("spectrum_of_points", &spectrumOfPoints, py::arg("points"), py::arg("k"), py::arg("precision"),
        py::arg("rings"), py::arg("batch"), py::arg("wrap"), py::arg("device"));
  m.def("measures_of_points", &measuresOfPoints, py::arg("points"), py::arg("measures"), py::arg("bins"),
        py::arg("wrap"), py::arg("device"));
  m.def("integrate", &integrate, py::arg("key"), py::arg("integrand"), py::arg("n"), py::arg("m"), py::arg("instances"),
        py::arg("seed"), py::arg("twin"), py::arg("device"));
  m.def("render", &render, py::arg("scene"), py::arg("key"), py::arg("spp"), py::arg("seed"), py::arg("domains"),
        py::arg("effects"), py::arg("device"));
  m.def("load_exr", &loadExr, py::arg("path"));
  m.def("load_state", &loadState, py::arg("path"), py::arg("rings"));
}
