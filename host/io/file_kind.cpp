#include "io/file_kind.h"

#include "common/error.h"

namespace stochspec {

const char* fileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::spectrumList:
      return "a spectrum experiment";
    case FileKind::theory:
      return "a theory experiment";
    case FileKind::integration:
      return "an integration experiment";
    case FileKind::sheet:
      return "a render sheet";
    case FileKind::scene:
      return "a scene";
  }
  return "";
}

const char* verbForKind(FileKind kind) {
  switch (kind) {
    case FileKind::spectrumList:
      return "run";
    case FileKind::theory:
      return "theory";
    case FileKind::integration:
      return "integrate";
    case FileKind::sheet:
    case FileKind::scene:
      return "render";
  }
  return "";
}

std::optional<FileKind> recognizeFile(const toml::table& root) {
  if (root.contains("sheet")) return FileKind::sheet;
  if (root.contains("camera")) return FileKind::scene;
  if (const auto kind = root["kind"].value<std::string>()) {
    if (*kind == "fig4" || *kind == "fig11" || *kind == "departures") return FileKind::theory;
    if (*kind == "convergence" || *kind == "fig10" || *kind == "hypotheses") return FileKind::integration;
    return std::nullopt;
  }
  // Integration files may leave out kind = "convergence" (fig6.toml does).
  if (root.contains("strategies") || root.contains("integrands")) return FileKind::integration;
  if (root.contains("spectrum")) return FileKind::spectrumList;
  return std::nullopt;
}

FileKind classifyFile(const std::string& file, const toml::table& root) {
  if (const auto kind = recognizeFile(root)) return *kind;
  const long line = root.contains("kind") ? long(root["kind"].node()->source().begin.line) : 1;
  throw Error(Exit::usage, file, line,
              "cannot tell what this file describes: expected [[spectrum]] runs, kind = fig4, fig11, departures, "
              "convergence, fig10 or hypotheses, a [sheet] or a scene's [camera]");
}

void requireVerb(const std::string& file, const toml::table& root, const std::string& verb) {
  const auto found = recognizeFile(root);
  if (!found) return;  // the verb's own loader says what is wrong with it
  const std::string owner = verbForKind(*found);
  if (verb == owner) return;
  std::string message =
      file + " is " + fileKindName(*found) + ", not for `" + verb + "`: run it with `stochspec run " + file + "`";
  if (owner != "run") message += " (or `stochspec " + owner + " " + file + "`)";
  throw Error(Exit::usage, message);
}

}  // namespace stochspec
