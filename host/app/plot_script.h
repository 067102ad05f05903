// Plots are Python scripts (matplotlib), run with Debian's interpreter after the data files are written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stochspec {

// Runs `script args…` with $STOCHSPEC_PYTHON, else /usr/bin/python3 (it carries python3-matplotlib; a python3
// earlier on PATH, such as pyenv's, may not), else python3, after committing the run's outputs so far (the script
// reads them). Throws Error(Exit::plot) if it fails.
void runPlotScript(const std::filesystem::path& script, const std::vector<std::string>& args);

}  // namespace stochspec
