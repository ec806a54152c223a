// The paper's eq. 2 (section 2.2): the center along one midline from the four ring edges,
// weighted by the widths of the ring's two sides, and two variants for comparison.
//
// All three take the edges in depth-map cells relative to the ROI's upper-left corner,
// the corner's coordinate in full-resolution pixels (`box_origin_px`: X_box or Y_box) and
// the grid factor (full-resolution pixels per depth-map cell; the paper's map was at half
// resolution, factor 2), and return the center coordinate in full-resolution pixels.
//
// Reading of the printed formula: with e1..e4 the first and last non-zero cell indices of
// each side, (e2 - e1 + 1) and (e4 - e3 + 1) are the sides' widths in cells and
// (e3 - e2 - 1) the number of empty cells between them, so eq. 2 places the center at
// e2 + gap * w_right / (w_left + w_right): nearer the thicker side. Note that for a
// symmetric ring it gives (e2 + e3 - 1) / 2, half a cell before the gap's middle cell
// (e2 + e3) / 2; with continuous edges (RingEdgesFromFit) the -1/+1/+2 terms are a further
// bias of the same order. We keep it exactly as printed; InnerMidpoint has no such offset.
#pragma once

#include "drogue/center/ring_edges.h"

namespace drogue {

// Eq. 2 as printed: box + [e2 + (e3 - e2 - 1)(e4 - e3 + 1) / (e2 - e1 + e4 - e3 + 2)] * grid.
// Throws InputError when the denominator is not positive (edges out of order).
double PaperEq2(const RingEdges& edges_cells, double box_origin_px, double grid_factor);

// Eq. 2 weighted by the other side: (e4 - e3 + 1) replaced by (e2 - e1 + 1) in the
// numerator, which puts the center nearer the thinner side.
double PaperEq2Mirrored(const RingEdges& edges_cells, double box_origin_px, double grid_factor);

// The unweighted midpoint of the inner edges: box + (e2 + e3) / 2 * grid.
double InnerMidpoint(const RingEdges& edges_cells, double box_origin_px, double grid_factor);

}  // namespace drogue
