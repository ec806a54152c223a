#include "drogue/center/paper_eq2.h"

#include "drogue/util/error.h"

namespace drogue {
namespace {

double Eq2WithWeight(const RingEdges& e, double weight_cells, double box_origin_px,
                     double grid_factor) {
  const double denominator = e.e2 - e.e1 + e.e4 - e.e3 + 2;
  CheckInput(denominator > 0, "PaperEq2: ring edges out of order (e2 - e1 + e4 - e3 + 2 <= 0)");
  return box_origin_px + (e.e2 + (e.e3 - e.e2 - 1) * weight_cells / denominator) * grid_factor;
}

}  // namespace

double PaperEq2(const RingEdges& edges_cells, double box_origin_px, double grid_factor) {
  return Eq2WithWeight(edges_cells, edges_cells.e4 - edges_cells.e3 + 1, box_origin_px,
                       grid_factor);
}

double PaperEq2Mirrored(const RingEdges& edges_cells, double box_origin_px, double grid_factor) {
  return Eq2WithWeight(edges_cells, edges_cells.e2 - edges_cells.e1 + 1, box_origin_px,
                       grid_factor);
}

double InnerMidpoint(const RingEdges& edges_cells, double box_origin_px, double grid_factor) {
  return box_origin_px + 0.5 * (edges_cells.e2 + edges_cells.e3) * grid_factor;
}

}  // namespace drogue
