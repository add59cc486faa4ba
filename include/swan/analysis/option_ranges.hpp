#pragma once
/// The allowed ranges of the options of `swan linearize` (--current as environment.current), `swan margins` and `swan
/// tune`, shared by the CLI (apps/swan) and the Python binding (python/src/analysis_binding.cpp) so the two cannot
/// drift apart (docs/analysis.md §10).
namespace swan::analysis_options {

struct OptionRange {
  double lo, hi;
};

inline constexpr OptionRange kSpeed{1e-3, 50.0};                ///< --speed, --speeds, --nominal [m/s]
inline constexpr OptionRange kClimbDeg{-89.0, 89.0};            ///< --climb [deg]
inline constexpr OptionRange kPhaseMarginDeg{0.0, 90.0};        ///< --pm [deg]
inline constexpr OptionRange kGainMarginDb{0.0, 60.0};          ///< --gm [dB]
inline constexpr OptionRange kDelayMarginSamples{0.0, 1000.0};  ///< --dm [samples]
inline constexpr OptionRange kCrossover{0.0, 100.0};            ///< --wc [rad/s]
inline constexpr OptionRange kIntegralMinRatio{0.0, 10.0};      ///< --ki-min [-]
inline constexpr OptionRange kCrossoverKeep{0.0, 4.0};          ///< --wc-keep [-]
inline constexpr OptionRange kCurrent{-10.0, 10.0};             ///< --current, each component [m/s]
inline constexpr OptionRange kHeadingDeg{-360.0, 360.0};        ///< --heading [deg]

}  // namespace swan::analysis_options
