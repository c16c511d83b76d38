#pragma once
// mode13/prepare.hpp — from a loaded mesh (double) to the pipeline's Mesh (fixed point).
//
// Load time, so floating point is allowed here: normals are computed in double and rounded
// once to Q12; positions are rounded to kPosBits.
#include "mode13/mesh.hpp"
#include "mode13/mesh_data.hpp"

namespace mode13 {

// Centres the mesh on its bounding-box centre and scales it so that its farthest vertex
// lies at distance 1. A mesh already so (centre within 1e-9, radius within 1e-9 of 1) is
// left exactly as it is.
void fit_unit(MeshData& mesh);

struct PrepareOptions {
  bool vertex_normals = true;  // false when nothing will be Gouraud-shaded
  int pos_bits = kPosBits;     // position fraction bits, kMinPosBits..kMaxPosBits (quality.hpp)
};

// Converts to fixed point; face normals from the first three corners (the seed's formula),
// vertex normals as the renormalised mean of the incident unit face normals; detects a
// closed convex mesh. Throws LoadError (naming the source) when a coordinate is beyond the
// limits of the fixed-point format.
Mesh prepare_mesh(const MeshData& data, PrepareOptions options = {});

}  // namespace mode13
