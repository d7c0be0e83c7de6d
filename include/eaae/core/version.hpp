#pragma once
namespace eaae {
const char* Version();    ///< Semantic version of the library.
const char* GitCommit();  ///< Commit the library was built from, or "unknown".
}  // namespace eaae
