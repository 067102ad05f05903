// What an experiment or scene file describes, so that `stochspec run FILE` can hand it to the verb that owns it
// and a verb given another verb's file can say which command to use instead.
//
//   [sheet]                          a render comparison sheet (experiments/fig7.toml)   → render
//   [camera]                         a scene (experiments/scenes/*.toml)                 → render
//   kind = fig4 | fig11 | departures the paper's theory against measurement              → theory
//   kind = convergence | fig10 | hypotheses  integration experiments (fig5, fig6, fig10, fig6-hypotheses) → integrate
//   [[spectrum]]                     a list of spectrum runs (fig2, samplers)             → run
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>

namespace stochspec {

enum class FileKind { spectrumList, theory, integration, sheet, scene };

const char* fileKindName(FileKind kind);  // "a spectrum experiment", "a render sheet", …
const char* verbForKind(FileKind kind);   // the specialised verb: run, theory, integrate, render

// The kind of `root`, or nothing when it looks like none of them (or names an unknown kind).
std::optional<FileKind> recognizeFile(const toml::table& root);

// The kind of `root`, parsed from `file`; Error(Exit::usage, file, …) when it is none of them.
FileKind classifyFile(const std::string& file, const toml::table& root);

// Error(Exit::usage) when `root` (parsed from `file`) is recognizably another verb's file, saying what to run
// instead. A file of no recognizable kind passes: the verb's own loader says what is wrong with it.
void requireVerb(const std::string& file, const toml::table& root, const std::string& verb);

}  // namespace stochspec
