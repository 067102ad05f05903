// Types of the spectrum stage's precision variants (docs/numerics.md, "Precision modes"). Each .comp that includes this
// is compiled several times with different defines (cmake/shaders.cmake):
//   SS_TABLE64     phasor tables and the outer-product sums in fp64 (mode fp64)
//   SS_SPECTRUM64  per-realization spectra and the Welford statistics in fp64 (modes exact32-acc64, fp64)
//   SS_NAIVE       phase 2π·(ω·x) rounded in fp32 and the driver's sin/cos (mode naive32)
#ifndef STOCHSPEC_PRECISION_GLSL
#define STOCHSPEC_PRECISION_GLSL

#if defined(SS_TABLE64) || defined(SS_SPECTRUM64)
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#endif
#ifdef SS_TABLE64
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#endif

#ifdef SS_TABLE64
#define table2 f64vec2
#else
#define table2 vec2
#endif

#ifdef SS_SPECTRUM64
#define spec_t double
#define spec2 f64vec2
#define spec4 f64vec4
#else
#define spec_t float
#define spec2 vec2
#define spec4 vec4
#endif

#endif
