// libFuzzer's entry for one parser, chosen at compile time (EAAE_FUZZ_ENTRY).
#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eaae::fuzz::EAAE_FUZZ_ENTRY(data, size);
}
