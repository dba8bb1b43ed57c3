// The consumer test: the installed library used as a client would (find_package or
// pkg-config). Loads a glTF from memory, optimizes it at the default bound, writes
// the result, loads it back and checks the bound with the library's compare.
//   animopt_consumer IN.glb OUT.glb   exit 0: written and within the bound
#include <animopt/compare.h>
#include <animopt/gltf/gltf_io.h>
#include <animopt/run.h>
#include <animopt/version.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: animopt_consumer IN.glb OUT.glb\n"), 1;
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto original = animopt::gltf::loadMemory(bytes.data(), bytes.size(), "", argv[1]);
  if (!original.ok()) return std::fprintf(stderr, "load: %s\n", original.status().message().c_str()), 2;

  animopt::RunOptions options;  // the default world bound: 0.1% of the reference size
  auto run = animopt::optimizeMemory(original.value(), animopt::gltf::FileFormat::kGlb, "out.glb", options);
  if (!run.ok()) return std::fprintf(stderr, "optimize: %s\n", run.status().message().c_str()), 3;
  const std::vector<uint8_t>& out = run->files.at(0).bytes;
  animopt::Status written = animopt::gltf::writeFileAtomically(argv[2], out);
  if (!written.ok()) return std::fprintf(stderr, "write: %s\n", written.message().c_str()), 4;

  auto optimized = animopt::gltf::loadFile(argv[2]);
  if (!optimized.ok()) return std::fprintf(stderr, "reload: %s\n", optimized.status().message().c_str()), 2;
  const animopt::CompareReport report =
      animopt::compareDocuments(original.value(), optimized.value(), animopt::CompareOptions());
  double reached = 0;
  for (const animopt::CompareAnimation& animation : report.animations)
    reached = animation.world.max_error > reached ? animation.world.max_error : reached;
  std::printf("animopt %s: %zu -> %zu bytes, animation %llu -> %llu bytes, world error %g of %g: %s\n",
              animopt::kVersion, bytes.size(), out.size(),
              static_cast<unsigned long long>(original->animationBytes()),
              static_cast<unsigned long long>(optimized->animationBytes()), reached, report.max_error,
              report.within ? "within the bound" : "ABOVE THE BOUND");
  return report.within && out.size() < bytes.size() ? 0 : 5;
}
