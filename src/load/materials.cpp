// materials.cpp — materials to ramps: by hand, by name, by nearest colour (OKLab).
#include "mode13/materials.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mode13/frame.hpp"
#include "mode13/ramp_spec.hpp"  // srgb_to_linear
#include "shown.hpp"

namespace mode13 {
namespace {

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// The material `name` names: its exact name, else the one material equal to it
// case-insensitively. -1 for none (or an ambiguous case-insensitive match).
int find_material(const MeshData& mesh, std::string_view name) {
  int folded = -1, matches = 0;
  for (size_t k = 0; k < mesh.materials.size(); ++k) {
    if (mesh.materials[k].name == name) return static_cast<int>(k);
    if (same_name(mesh.materials[k].name, name)) {
      folded = static_cast<int>(k);
      ++matches;
    }
  }
  return matches == 1 ? folded : -1;
}

double distance2(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return d0 * d0 + d1 * d1 + d2 * d2;
}

// The palette's ramp named `name`, case-insensitive; -1 for none.
int ramp_named(const Palette& palette, std::string_view name) {
  for (int r = 0; r < kRamps; ++r)
    if (!palette.ramp_names[r].empty() && same_name(palette.ramp_names[r], name)) return r;
  return -1;
}

// Materials merged into one ramp.
struct Group {
  std::vector<const MaterialData*> members;
  Vec3d linear;  // the mean Kd
};

// Merges the two groups whose colours are nearest (OKLab), again and again, until `count`
// are left: the lower-placed group takes the other's members and their mean colour, and ties
// go to the pair first in order (the lower first index, then the lower second).
//
// Each live group keeps its nearest among those after it; a merge changes only the merged
// group's distances, so only the rows that pointed at either of the two are searched again —
// the same merges as searching all pairs each time, in about N^2 rather than N^3 (2000
// materials once took a minute).
void merge_nearest(std::vector<Group>& groups, size_t count) {
  const size_t n = groups.size();
  if (n <= count) return;
  constexpr size_t kNone = SIZE_MAX;
  std::vector<std::array<double, 3>> lab(n);
  for (size_t i = 0; i < n; ++i) lab[i] = oklab_from_linear(groups[i].linear);
  std::vector<bool> live(n, true);
  struct Nearest {
    double d = std::numeric_limits<double>::infinity();
    size_t j = kNone;
  };
  std::vector<Nearest> nearest(n);
  const auto search = [&](size_t i) {
    nearest[i] = {};
    for (size_t j = i + 1; j < n; ++j) {
      if (!live[j]) continue;
      const double d = distance2(lab[i], lab[j]);
      if (d < nearest[i].d) nearest[i] = {d, j};
    }
  };
  for (size_t i = 0; i < n; ++i) search(i);
  for (size_t left = n; left > count; --left) {
    size_t a = kNone;
    for (size_t i = 0; i < n; ++i)
      if (live[i] && nearest[i].j != kNone && (a == kNone || nearest[i].d < nearest[a].d)) a = i;
    const size_t b = nearest[a].j;
    Group& into = groups[a];
    const double na = static_cast<double>(into.members.size()), nb = static_cast<double>(groups[b].members.size());
    for (int c = 0; c < 3; ++c) into.linear[c] = (into.linear[c] * na + groups[b].linear[c] * nb) / (na + nb);
    into.members.insert(into.members.end(), groups[b].members.begin(), groups[b].members.end());
    live[b] = false;
    lab[a] = oklab_from_linear(into.linear);
    search(a);
    for (size_t i = 0; i < a; ++i) {
      if (!live[i]) continue;
      if (nearest[i].j == a || nearest[i].j == b) {
        search(i);
      } else if (const double d = distance2(lab[i], lab[a]); d < nearest[i].d || (d == nearest[i].d && a < nearest[i].j)) {
        nearest[i] = {d, a};
      }
    }
    for (size_t i = a + 1; i < b; ++i)
      if (live[i] && nearest[i].j == b) search(i);
  }
  std::vector<Group> kept;
  for (size_t i = 0; i < n; ++i)
    if (live[i]) kept.push_back(std::move(groups[i]));
  groups = std::move(kept);
}

}  // namespace

bool parse_material_choice(std::string_view text, MaterialChoice& out) {
  const size_t eq = text.rfind('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size()) return false;
  out.material = std::string(text.substr(0, eq));
  out.ramp = std::string(text.substr(eq + 1));
  return true;
}

int find_ramp(const Palette& palette, std::string_view text) {
  if (!text.empty() && text.size() <= 2 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const int index = std::stoi(std::string(text));
    return index < kRamps ? index : -1;
  }
  return ramp_named(palette, text);
}

// Björn Ottosson's OKLab, from linear sRGB.
std::array<double, 3> oklab_from_linear(const Vec3d& c) {
  const double l = std::cbrt(0.4122214708 * c[0] + 0.5363325363 * c[1] + 0.0514459929 * c[2]);
  const double m = std::cbrt(0.2119034982 * c[0] + 0.6806995451 * c[1] + 0.1073969566 * c[2]);
  const double s = std::cbrt(0.0883024619 * c[0] + 0.2817188376 * c[1] + 0.6299787005 * c[2]);
  return {0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s,
          1.9779984951 * l - 2.4285922050 * m + 0.4505937099 * s,
          0.0259040371 * l + 0.7827717662 * m - 0.8086757660 * s};
}

std::array<double, 3> oklab_from_srgb(Rgb c) {
  return oklab_from_linear({srgb_to_linear(c.r / 255.0), srgb_to_linear(c.g / 255.0),
                            srgb_to_linear(c.b / 255.0)});
}

int nearest_ramp(const Palette& palette, const Vec3d& kd) {
  const auto target = oklab_from_linear({std::clamp(kd[0], 0.0, 1.0), std::clamp(kd[1], 0.0, 1.0),
                                         std::clamp(kd[2], 0.0, 1.0)});
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int r = 0; r < kRamps; ++r) {
    const double d = distance2(target, oklab_from_srgb(palette.colors[palette_index(r, kMaxShade)]));
    if (d < best_d) {
      best_d = d;
      best = r;
    }
  }
  return best;
}

std::vector<MaterialRamp> assign_ramps(MeshData& mesh, const Palette& palette,
                                       std::span<const MaterialChoice> chosen, bool ramp_given) {
  std::vector<MaterialRamp> out(mesh.materials.size());
  for (size_t k = 0; k < out.size(); ++k) {
    MaterialRamp& m = out[k];
    m.material = mesh.materials[k].name;
    if (ramp_given) continue;
    // By name only: a material called "3" is not ramp 3.
    const int named = ramp_named(palette, m.material);
    if (named >= 0) {
      m.ramp = static_cast<uint8_t>(named);
      m.reason = RampReason::Name;
    } else {
      m.ramp = static_cast<uint8_t>(nearest_ramp(palette, mesh.materials[k].kd));
      m.reason = RampReason::Nearest;
    }
  }
  for (const MaterialChoice& choice : chosen) {
    const int k = find_material(mesh, choice.material);
    const std::string given = "--material " + shown(choice.material) + "=" + shown(choice.ramp) + ": ";
    if (k < 0) {
      std::vector<std::string> known;
      for (const MaterialData& m : mesh.materials) known.push_back(m.name);
      throw std::invalid_argument(given + mesh.source + " has no material '" + shown(choice.material) +
                                  "' (expected one of: " + (known.empty() ? "none, it has no materials" : listed(known)) + ")");
    }
    const int ramp = find_ramp(palette, choice.ramp);
    if (ramp < 0)
      throw std::invalid_argument(given + "no ramp '" + shown(choice.ramp) +
                                  "' (expected 0..15 or a ramp name of the palette)");
    out[k].ramp = static_cast<uint8_t>(ramp);
    out[k].reason = RampReason::Chosen;
  }
  for (PolygonData& p : mesh.polygons)
    p.ramp = p.material >= 0 && static_cast<size_t>(p.material) < out.size() ? out[p.material].ramp : kObjectRamp;
  return out;
}

RampSpec spec_from_materials(const MeshData& mesh, Warnings& merged) {
  std::vector<bool> used(mesh.materials.size(), false);
  for (const PolygonData& p : mesh.polygons)
    if (p.material >= 0 && static_cast<size_t>(p.material) < used.size()) used[p.material] = true;
  if (std::find(used.begin(), used.end(), true) == used.end()) used.assign(used.size(), true);
  std::vector<Group> groups;
  for (size_t k = 0; k < mesh.materials.size(); ++k)
    if (used[k]) groups.push_back({{&mesh.materials[k]}, mesh.materials[k].kd});
  if (groups.empty())
    throw LoadError(mesh.source + ": no materials (expected mtllib and newmtl with Kd to make ramps from)");
  merge_nearest(groups, kRamps);
  RampSpec spec = default_ramp_spec();
  std::vector<std::string> taken;
  for (size_t g = 0; g < groups.size(); ++g) {
    const int slot = static_cast<int>((g + 1) % kRamps);  // 1..15, then 0
    RampDef ramp;
    ramp.name = ramp_name_from(groups[g].members.front()->name, taken, "material");
    ramp.form = RampForm::Base;
    auto byte = [](double linear) {
      return static_cast<uint8_t>(std::lround(255 * linear_to_srgb(std::clamp(linear, 0.0, 1.0))));
    };
    ramp.lit = {byte(groups[g].linear[0]), byte(groups[g].linear[1]), byte(groups[g].linear[2])};
    spec.ramps[slot] = ramp;
    taken.push_back(ramp.name);
    if (groups[g].members.size() > 1) {
      std::vector<std::string> names;
      for (const MaterialData* m : groups[g].members) names.push_back(m->name);
      merged.push_back("materials " + listed(names) + " share ramp " + std::to_string(slot) + " (" + ramp.name +
                       "): more than 16 materials, the nearest colours merged");
    }
  }
  for (size_t slot = groups.size() + 1; slot < static_cast<size_t>(kRamps) + (groups.size() < 16 ? 1 : 0); ++slot) {
    RampDef& left = spec.ramps[slot % kRamps];
    for (const std::string& t : taken)
      if (same_name(t, left.name)) left.name = left.name.substr(0, 21) + " (built-in)";
  }
  return spec;
}

std::vector<int> ramps_used(const Mesh& mesh, int object_ramp) {
  if (object_ramp < 0 || object_ramp >= kRamps)
    throw std::invalid_argument("object ramp " + std::to_string(object_ramp) + " (expected 0..15)");
  std::array<bool, kRamps> used{};
  for (const Polygon& p : mesh.polygons) used[p.ramp == kObjectRamp ? object_ramp : p.ramp] = true;
  std::vector<int> out;
  for (int r = 0; r < kRamps; ++r)
    if (used[r]) out.push_back(r);
  return out;
}

std::string describe(std::span<const MaterialRamp> ramps, const Palette& palette) {
  std::string out;
  for (const MaterialRamp& m : ramps) {
    out += "material " + m.material + ": ";
    if (m.reason == RampReason::Object) {
      out += "the object's ramp (--ramp given)\n";
      continue;
    }
    out += "ramp " + std::to_string(m.ramp);
    if (!palette.ramp_names[m.ramp].empty()) out += " (" + palette.ramp_names[m.ramp] + ")";
    out += m.reason == RampReason::Chosen ? ", chosen\n" : m.reason == RampReason::Name ? ", by name\n" : ", nearest colour\n";
  }
  return out;
}

}  // namespace mode13
