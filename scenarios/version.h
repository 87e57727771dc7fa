#pragma once
// The version of vtrbench and of the formats of its result files, written into each of them.

namespace vtrb::scenarios {

/// This build's version ("MAJOR.MINOR.PATCH", the CMake project's).
inline constexpr const char* kVtrbenchVersion = VTRB_VERSION;

/// Versions of the result formats; each grows when a key changes meaning or goes away (new keys
/// may be added at the same version).
inline constexpr int kSummaryFormatVersion = 1;  ///< run's summary.json
inline constexpr int kCompareFormatVersion = 1;  ///< compare's compare.json
inline constexpr int kSweepFormatVersion = 1;    ///< sweep's sweep.json

}  // namespace vtrb::scenarios
