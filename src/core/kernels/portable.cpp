// The portable kernels: four lanes in vector extensions alone, no intrinsics and no flags;
// what i686 and AArch64 run, and the copy every other is held to.
#include "kernels/table.hpp"
#include "kernels/vertices.hpp"

namespace mode13::kernels {
namespace {

void shade_normals_portable(const Vec3Q12* normals, size_t count, Vec3Q12 l, const detail::ShadeRule& rule,
                            int32_t* out) {
  shade_normals_from(0, normals, count, l, rule, out);
}

constexpr Kernels make_portable() {
  Kernels k = fill_kernels<Lanes<4, Plain>>("portable");
  k.transform = transform_plain;
  k.shade_normals = shade_normals_portable;
  k.shade_points = nullptr;
  return k;
}

}  // namespace

constinit const Kernels kPortable = make_portable();

}  // namespace mode13::kernels
