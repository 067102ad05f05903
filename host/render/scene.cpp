#include "render/scene.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string_view>
#include <utility>

#include "common/error.h"
#include "io/toml_fields.h"
#include "render/geometry.h"

namespace stochspec {
namespace {

bool finite(const Vec3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

// Below this relative cross-product size two directions count as parallel (the renderer divides by it).
constexpr double kParallel = 1e-9;

std::string show(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// One table of the scene file: typed reads that reject anything the renderer could not trust, naming the line.
class Fields {
 public:
  Fields(const toml::table& table, const std::string& file, std::string where)
      : t_(table), f_(table, file, where), file_(file), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& message) const { f_.fail(key, message); }
  long tableLine() const { return f_.tableLine(); }
  bool has(const std::string& key) const { return t_.contains(key); }
  void onlyKeys(std::initializer_list<std::string_view> allowed) const { f_.onlyKeys(allowed); }

  void require(const std::string& key) const {
    if (!has(key)) throw Error(Exit::usage, file_, tableLine(), where_ + " needs '" + key + "'");
  }

  double number(const std::string& key) const {
    require(key);
    return number(key, 0);
  }
  double number(const std::string& key, double fallback) const { return f_.number(key, fallback); }
  double positive(const std::string& key) const {
    const double x = number(key);
    if (x <= 0) fail(key, "'" + key + "' must be > 0 (got " + show(x) + ")");
    return x;
  }

  std::string name(const std::string& fallback) const {
    const std::string s = f_.text("name", fallback);
    if (s.empty()) fail("name", "'name' must not be empty");
    return s;
  }
  // The scene's name also names its output files.
  std::string fileName(const std::string& fallback) const { return f_.fileName("name", fallback); }
  std::string text(const std::string& key) const {
    require(key);
    return f_.text(key, "");
  }
  long long integer(const std::string& key, long long fallback, const IntBound& bound) const {
    return f_.integer(key, fallback, bound);
  }

  Vec3 vec(const std::string& key) const {
    require(key);
    const toml::array* a = t_.get(key)->as_array();
    if (!a || a->size() != 3) fail(key, "'" + key + "' must be an array of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      const toml::node& x = (*a)[std::size_t(i)];
      if (!x.is_number()) fail(key, "'" + key + "' must be an array of 3 numbers");
      v[i] = *x.value<double>();
    }
    if (!finite(v)) fail(key, "'" + key + "' must be finite");
    return v;
  }
  Vec3 vec(const std::string& key, const Vec3& fallback) const { return has(key) ? vec(key) : fallback; }

  Vec3 colour(const std::string& key) const {
    const Vec3 c = vec(key);
    if (c[0] < 0 || c[1] < 0 || c[2] < 0) fail(key, "'" + key + "' components must be ≥ 0");
    return c;
  }
  Vec3 colour(const std::string& key, const Vec3& fallback) const { return has(key) ? colour(key) : fallback; }

  Vec3 unit(const std::string& key) const {
    const Vec3 v = vec(key);
    const double n = glm::length(v);
    if (!(n > 0) || !std::isfinite(n)) fail(key, "'" + key + "' must be a nonzero vector");
    return v * (1 / n);
  }

  void edges(Vec3& edge1, Vec3& edge2) const {
    edge1 = vec("edge1");
    edge2 = vec("edge2");
    const double n1 = glm::length(edge1), n2 = glm::length(edge2);
    if (!(n1 > 0) || !std::isfinite(n1)) fail("edge1", "'edge1' must be a nonzero vector");
    if (!(n2 > 0) || !std::isfinite(n2)) fail("edge2", "'edge2' must be a nonzero vector");
    if (!(glm::length(glm::cross(edge1, edge2)) > kParallel * n1 * n2))
      fail("edge2", "'edge1' and 'edge2' are parallel");
  }

  const toml::node* node(const std::string& key) const { return t_.get(key); }

 private:
  const toml::table& t_;
  TomlFields f_;
  std::string file_, where_;
};

// Velocity from `velocity` or from `end`, the position of `start` at shutter close.
Vec3 motion(const Fields& f, const Vec3& start, const Camera& camera) {
  if (f.has("velocity") && f.has("end")) f.fail("end", "give 'velocity' or 'end', not both");
  if (f.has("velocity")) return f.vec("velocity");
  if (!f.has("end")) return {0, 0, 0};
  const Vec3 end = f.vec("end");
  const double interval = camera.shutterClose - camera.shutterOpen;
  if (interval == 0) {
    if (end != start) f.fail("end", "'end' needs a shutter interval ([camera] shutter = [open, close], close > open)");
    return {0, 0, 0};
  }
  const Vec3 velocity = (end - start) * (1 / interval);
  if (!finite(velocity)) f.fail("end", "'end' gives an infinite velocity over the shutter interval");
  return velocity;
}

Camera loadCamera(const Fields& f) {
  f.onlyKeys({"position", "target", "up", "fov", "resolution", "aperture", "focus_distance", "shutter", "antialias"});
  Camera c;
  c.position = f.vec("position");
  c.target = f.vec("target");
  const Vec3 view = c.target - c.position;
  const double distance = glm::length(view);
  if (!(distance > 0) || !std::isfinite(distance)) f.fail("target", "'target' must differ from 'position'");
  c.up = f.vec("up", c.up);
  const double up = glm::length(c.up);
  if (!(up > 0) || !std::isfinite(up)) f.fail("up", "'up' must be a nonzero vector");
  if (!(glm::length(glm::cross(view, c.up)) > kParallel * distance * up))
    f.fail("up", "'up' must not be parallel to the view direction");
  c.fovY = f.number("fov");
  if (!(c.fovY > 0 && c.fovY < 180)) f.fail("fov", "'fov' must be in (0, 180) degrees (got " + show(c.fovY) + ")");

  f.require("resolution");
  const toml::array* size = f.node("resolution")->as_array();
  const std::string badSize = "'resolution' must be [width, height], integers in [1, 16384]";
  if (!size || size->size() != 2) f.fail("resolution", badSize);
  int wh[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const std::optional<std::int64_t> n = (*size)[i].value_exact<std::int64_t>();
    if (!n || *n < 1 || *n > 16384) f.fail("resolution", badSize);
    wh[i] = int(*n);
  }
  c.width = wh[0];
  c.height = wh[1];

  c.apertureRadius = f.number("aperture", 0);
  if (c.apertureRadius < 0) f.fail("aperture", "'aperture' must be ≥ 0 (got " + show(c.apertureRadius) + ")");
  c.focusDistance = f.has("focus_distance") ? f.positive("focus_distance") : distance;
  if (f.has("antialias")) {
    const std::optional<bool> antialias = f.node("antialias")->value_exact<bool>();
    if (!antialias) f.fail("antialias", "'antialias' must be true or false");
    c.antialias = *antialias;
  }

  if (f.has("shutter")) {
    const toml::array* shutter = f.node("shutter")->as_array();
    const std::string badShutter = "'shutter' must be [open, close], finite numbers with close ≥ open";
    if (!shutter || shutter->size() != 2 || !(*shutter)[0].is_number() || !(*shutter)[1].is_number())
      f.fail("shutter", badShutter);
    c.shutterOpen = *(*shutter)[0].value<double>();
    c.shutterClose = *(*shutter)[1].value<double>();
    if (!std::isfinite(c.shutterOpen) || !std::isfinite(c.shutterClose) || c.shutterClose < c.shutterOpen)
      f.fail("shutter", badShutter);
  }
  return c;
}

Shape loadShape(const toml::table& table, const std::string& file, ShapeKind kind, const std::string& kindName,
                std::size_t index, const Camera& camera) {
  const Fields f(table, file, "[[" + kindName + "]]");
  Shape s;
  s.kind = kind;
  s.line = f.tableLine();
  if (kind == ShapeKind::sphere) {
    f.onlyKeys({"center", "radius", "albedo", "emission", "velocity", "end", "name"});
    s.center = f.vec("center");
    s.radius = f.positive("radius");
  } else if (kind == ShapeKind::quad) {
    f.onlyKeys({"corner", "edge1", "edge2", "albedo", "emission", "velocity", "end", "name"});
    s.center = f.vec("corner");
    f.edges(s.edge1, s.edge2);
  } else {
    f.onlyKeys({"center", "normal", "radius", "albedo", "emission", "velocity", "end", "name"});
    s.center = f.vec("center");
    s.normal = f.unit("normal");
    s.radius = f.positive("radius");
  }
  s.albedo = f.colour("albedo", {0.8, 0.8, 0.8});
  // Diffuse reflection cannot return more light than arrives.
  if (s.albedo[0] > 1 || s.albedo[1] > 1 || s.albedo[2] > 1) f.fail("albedo", "'albedo' components must be ≤ 1");
  s.emission = f.colour("emission", {0, 0, 0});
  s.velocity = motion(f, s.center, camera);
  s.name = f.name(kindName + " " + std::to_string(index + 1));
  return s;
}

Light loadLight(const toml::table& table, const std::string& file) {
  const Fields f(table, file, "[[light]]");
  Light l;
  l.line = f.tableLine();
  const std::string type = f.text("type");
  if (type == "point") {
    f.onlyKeys({"type", "position", "intensity"});
    l.kind = LightKind::point;
    l.position = f.vec("position");
    l.intensity = f.colour("intensity");
  } else if (type == "disc") {
    f.onlyKeys({"type", "center", "normal", "radius", "radiance"});
    l.kind = LightKind::disc;
    l.position = f.vec("center");
    l.normal = f.unit("normal");
    l.radius = f.positive("radius");
    l.intensity = f.colour("radiance");
  } else if (type == "quad") {
    f.onlyKeys({"type", "corner", "edge1", "edge2", "radiance"});
    l.kind = LightKind::quad;
    l.position = f.vec("corner");
    f.edges(l.edge1, l.edge2);
    l.intensity = f.colour("radiance");
  } else {
    f.fail("type", "unknown light type '" + type + "' (point, disc, quad)");
  }
  return l;
}

// The [[name]] tables of the file; a single [name] table is a mistake the user should hear about.
std::vector<const toml::table*> tables(const toml::table& root, const Fields& f, const std::string& name) {
  std::vector<const toml::table*> out;
  const toml::node* node = root.get(name);
  if (!node) return out;
  if (!node->is_array_of_tables()) f.fail(name, "'" + name + "' must be a list of tables: write [[" + name + "]]");
  for (const toml::node& t : *node->as_array()) out.push_back(t.as_table());
  return out;
}

}  // namespace

Scene loadScene(const std::string& file) {
  const toml::table root = parseExperimentFile(file, "scene");
  const Fields f(root, file, "the scene");
  f.onlyKeys({"name", "background", "light_samples", "camera", "sphere", "quad", "disc", "light"});
  Scene scene;
  scene.file = file;
  scene.name = f.fileName(std::filesystem::path(file).stem().string());
  scene.background = f.colour("background", scene.background);
  scene.lightSamples = int(f.integer("light_samples", 1, {"'light_samples'", 1, 65536}));

  const toml::node* camera = root.get("camera");
  if (!camera) throw Error(Exit::usage, file, 1, "missing [camera]");
  if (!camera->is_table()) f.fail("camera", "'camera' must be a table: write [camera]");
  scene.camera = loadCamera(Fields(*camera->as_table(), file, "[camera]"));

  const std::pair<ShapeKind, const char*> kinds[] = {
      {ShapeKind::sphere, "sphere"}, {ShapeKind::quad, "quad"}, {ShapeKind::disc, "disc"}};
  for (const auto& [kind, name] : kinds) {
    const std::vector<const toml::table*> list = tables(root, f, name);
    for (std::size_t i = 0; i < list.size(); ++i)
      scene.shapes.push_back(loadShape(*list[i], file, kind, name, i, scene.camera));
  }
  // File order, so that messages and the renderer's shape indices follow what the user wrote.
  std::stable_sort(scene.shapes.begin(), scene.shapes.end(),
                   [](const Shape& a, const Shape& b) { return a.line < b.line; });
  for (const toml::table* t : tables(root, f, "light")) scene.lights.push_back(loadLight(*t, file));
  if (scene.shapes.empty() && scene.lights.empty())
    throw Error(Exit::usage, file, 1, "the scene has no shapes and no lights");
  return scene;
}

}  // namespace stochspec
