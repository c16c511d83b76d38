// The checks every draw makes of what it is given: a mesh's structure and ranges
// (check_mesh, and the O(1) comparison with what was last checked), and the thread a
// Workspace belongs to.
#include <stdexcept>
#include <string>

#include "mode13/pipeline.hpp"

namespace mode13 {

void check_mesh(const Mesh& mesh) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("Mesh: " + what); };
  if (mesh.pos_bits < kMinPosBits || mesh.pos_bits > kMaxPosBits)
    fail("pos_bits " + std::to_string(mesh.pos_bits) + " is outside " +
         std::to_string(kMinPosBits) + ".." + std::to_string(kMaxPosBits));
  if (mesh.radius < 0) fail("negative radius");
  if (!mesh.vertex_normals.empty() && mesh.vertex_normals.size() != mesh.positions.size())
    fail("vertex_normals must be empty or one per position");
  // kMaxCoord in the mesh's own format; |p|^2 < 3 * 2^60 and radius^2 < 2^62 fit 64 bits.
  const int64_t limit = int64_t{kMaxCoord} >> (kPosBits - mesh.pos_bits);
  const uint64_t radius2 = static_cast<uint64_t>(int64_t{mesh.radius} * mesh.radius);
  for (size_t k = 0; k < mesh.positions.size(); ++k) {
    const Vec3Pos p = mesh.positions[k];
    const int64_t x = p.x, y = p.y, z = p.z;
    if (x < -limit || x > limit || y < -limit || y > limit || z < -limit || z > limit)
      fail("position " + std::to_string(k) + " (" + std::to_string(x) + ", " + std::to_string(y) +
           ", " + std::to_string(z) + ") lies beyond ±16384 units (±" + std::to_string(limit) +
           " at pos_bits " + std::to_string(mesh.pos_bits) + ")");
    if (static_cast<uint64_t>(x * x) + static_cast<uint64_t>(y * y) + static_cast<uint64_t>(z * z) >
        radius2)
      fail("position " + std::to_string(k) + " lies farther from the origin than radius " +
           std::to_string(mesh.radius));
  }
  constexpr int32_t kNormalLimit = kQ12One + kQ12One / 64;
  auto normal_ok = [](Vec3Q12 n) {
    for (const Q12 c : {n.x, n.y, n.z})
      if (c.raw() < -kNormalLimit || c.raw() > kNormalLimit) return false;
    return true;
  };
  for (size_t k = 0; k < mesh.vertex_normals.size(); ++k)
    if (!normal_ok(mesh.vertex_normals[k]))
      fail("vertex normal " + std::to_string(k) + " has a component beyond ±4096 (1 + 1/64)");
  for (size_t k = 0; k < mesh.polygons.size(); ++k) {
    const Polygon& polygon = mesh.polygons[k];
    auto name = [k] { return "polygon " + std::to_string(k); };  // built only to fail
    if (polygon.count < 3 || polygon.count > kMaxPolygonCorners)
      fail(name() + " has " + std::to_string(polygon.count) + " corners (3..64)");
    if (polygon.first > mesh.corners.size() || polygon.count > mesh.corners.size() - polygon.first)
      fail(name() + "'s corners run past Mesh::corners");
    for (uint32_t c = polygon.first; c < polygon.first + polygon.count; ++c)
      if (mesh.corners[c] >= mesh.positions.size())
        fail(name() + " names position " + std::to_string(mesh.corners[c]) + " of " +
             std::to_string(mesh.positions.size()));
    if (polygon.ramp >= kRamps && polygon.ramp != kObjectRamp)
      fail(name() + "'s ramp " + std::to_string(polygon.ramp) + " is outside 0..15");
    if (!normal_ok(polygon.normal)) fail(name() + "'s normal has a component beyond ±4096 (1 + 1/64)");
  }
}

void check_mesh(Mesh& mesh) {
  check_mesh(static_cast<const Mesh&>(mesh));
  mesh.checked = seal_of(mesh);
}

void require_checked_mesh(const Mesh& mesh) {
  if (mesh.checked != seal_of(mesh)) check_mesh(mesh);
}

void ThreadOwner::claim(const char* call) {
  const std::thread::id me = std::this_thread::get_id();
  std::thread::id owner = owner_.load(std::memory_order_relaxed);
  if (owner == me) return;
  if (owner == std::thread::id{} &&
      owner_.compare_exchange_strong(owner, me, std::memory_order_relaxed))
    return;
  throw std::logic_error(std::string(call) +
                         ": this Workspace belongs to another thread (one Workspace per "
                         "thread; Workspace::thread.release() hands it on)");
}

}  // namespace mode13
