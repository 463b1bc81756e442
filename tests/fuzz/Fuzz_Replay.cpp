// Runs the fuzz target's LLVMFuzzerTestOneInput on the files named on the
// command line, without libFuzzer: any compiler, any build. CTest runs it
// on the seed decks and on tests/fuzz/regressions/ (inputs that once
// crashed, fixed since), so a sanitizer build replays them.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv)
{
  int ran = 0;
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::cerr << "fuzz-replay: cannot read " << argv[i] << "\n";
      return 2;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++ran;
  }
  std::cout << "fuzz-replay: " << ran << " inputs, no crash\n";
  return 0;
}
