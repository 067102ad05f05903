// The render-shard tests' scene (tests/test_shard_render.cpp, test_render_resume.cpp, test_shard_sheet.cpp): a
// sphere on a floor under a light. Each effect is one option: soft shadows need a disc light (`lightSamples`
// visibility rays per estimate; 0: a point light), defocus an aperture, motion blur a moving sphere and a shutter.
#pragma once

#include <string>

namespace stochspec {

struct TestScene {
  std::string name = "tiny";
  int width = 8, height = 6;
  int lightSamples = 0;
  bool defocus = false, motion = false;
};

inline std::string sceneToml(const TestScene& s) {
  std::string t = "name = \"" + s.name + "\"\n";
  if (s.lightSamples > 0) t += "light_samples = " + std::to_string(s.lightSamples) + "\n";
  t += "[camera]\nposition = [0, 1, 4]\ntarget = [0, 0, 0]\nfov = 40\nresolution = [" + std::to_string(s.width) + ", " +
       std::to_string(s.height) + "]\n";
  if (s.defocus) t += "aperture = 0.1\n";
  if (s.motion) t += "shutter = [0, 1]\n";
  t += "[[sphere]]\ncenter = [0, 0, 0]\nradius = 0.8\nalbedo = [0.8, 0.8, 0.8]\n";
  if (s.motion) t += "velocity = [0.5, 0, 0]\n";
  t += "[[quad]]\ncorner = [-3, -0.8, -3]\nedge1 = [0, 0, 6]\nedge2 = [6, 0, 0]\nalbedo = [0.5, 0.5, 0.5]\n";
  t += s.lightSamples > 0 ? "[[light]]\ntype = \"disc\"\ncenter = [0, 3, 0]\nnormal = [0, -1, 0]\nradius = 0.5\n"
                            "radiance = [5, 5, 5]\n"
                          : "[[light]]\ntype = \"point\"\nposition = [0, 3, 0]\nintensity = [5, 5, 5]\n";
  return t;
}

}  // namespace stochspec
