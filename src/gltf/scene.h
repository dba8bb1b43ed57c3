// Rest-pose scene math: node matrices, world transforms, the reference size.
#pragma once

#include "gltf/document_impl.h"

namespace animopt::gltf {

// Fills node.translation/rotation/scale from node.matrix (column-major, no shear assumed).
void decomposeMatrix(Node& node);

// Fills doc.world_matrices (parents before children; the hierarchy is known to be a
// forest) and doc.reference_size / reference_basis: the diagonal of the box around
// the rest-pose world positions of the skin joints; else of the animated nodes and
// their descendants; else of all nodes; else of the meshes' POSITION bounds; else 1.
void computeWorldAndReference(Document::Impl& doc);

}  // namespace animopt::gltf
