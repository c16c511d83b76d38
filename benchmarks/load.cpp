// benchmarks/load.cpp — loading an OBJ file (issue 12, item 7): a 512 x 256 torus of
// 131 072 quads, its coordinates written with six decimals (%f, as most exporters do) or
// nine significant digits (%.9g, as write_obj does), about 7.5 MB of text.
//   BM_ParseObj     parse_obj on the text in memory: records, then clean_polygons.
//   BM_LoadObj      load_obj on a file: the read as well.
//   BM_PrepareMesh  prepare_mesh of the parsed mesh, with vertex normals (Gouraud), as
//                   `mode13 render --mesh` does after loading.
// Items are faces (the file's `f` records).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "mode13/files.hpp"
#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {
namespace {

constexpr int kMajor = 512, kMinor = 256;

// The torus as OBJ text; digits 6 writes %f, anything else %.9g.
std::string torus_text(int digits) {
  const MeshData torus = make_torus(kMajor, kMinor);
  const char* format = digits == 6 ? "v %f %f %f\n" : "v %.9g %.9g %.9g\n";
  std::string text;
  char line[128];
  for (const Vec3d& p : torus.positions) {
    std::snprintf(line, sizeof line, format, p[0], p[1], p[2]);
    text += line;
  }
  for (const PolygonData& poly : torus.polygons) {
    text += 'f';
    for (uint32_t c : poly.corners) text += ' ' + std::to_string(c + 1);
    text += '\n';
  }
  return text;
}

const std::string& text_of(int digits) {
  static const std::string six = torus_text(6), nine = torus_text(9);
  return digits == 6 ? six : nine;
}

void BM_ParseObj(benchmark::State& state) {
  const std::string& text = text_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Warnings warnings;
    MeshData mesh = parse_obj(text, "torus.obj", warnings);
    benchmark::DoNotOptimize(mesh.polygons.data());
  }
  state.SetItemsProcessed(state.iterations() * kMajor * kMinor);
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ParseObj)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);

void BM_LoadObj(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "mode13-bench-torus.obj").string();
  write_file_atomically(path, text_of(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    Warnings warnings;
    MeshData mesh = load_obj(path, warnings);
    benchmark::DoNotOptimize(mesh.polygons.data());
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * kMajor * kMinor);
}
BENCHMARK(BM_LoadObj)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);

void BM_PrepareMesh(benchmark::State& state) {
  Warnings warnings;
  const MeshData mesh = parse_obj(text_of(9), "torus.obj", warnings);
  for (auto _ : state) {
    Mesh prepared = prepare_mesh(mesh, {.vertex_normals = true});
    benchmark::DoNotOptimize(prepared.polygons.data());
  }
  state.SetItemsProcessed(state.iterations() * kMajor * kMinor);
}
BENCHMARK(BM_PrepareMesh)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mode13

BENCHMARK_MAIN();
