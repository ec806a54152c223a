#include "drogue/sim/drogue_model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

constexpr double kTightMm = 1e-9;

DrogueModel PlainModel() {
  DrogueModel model;
  model.texture_contrast = 0;
  return model;
}

TEST(IntersectDrogue, RayAlongTheAxisHitsTheHoleAtTheCouplingFace) {
  const DrogueModel model = PlainModel();
  const DrogueHit hit = IntersectDrogue(model, {0, 0, -2000}, {0, 0, 1});
  ASSERT_EQ(hit.surface, DrogueSurface::kCouplingFace);
  EXPECT_NEAR(hit.distance_mm, 2000 + model.depth_mm, kTightMm);
  EXPECT_NEAR(cv::norm(hit.point_in_drogue_mm - cv::Vec3d(0, 0, model.depth_mm)), 0, kTightMm);
  EXPECT_NEAR(cv::norm(hit.normal_in_drogue - cv::Vec3d(0, 0, -1)), 0, kTightMm);
  EXPECT_DOUBLE_EQ(hit.albedo, model.hole_albedo);
}

TEST(IntersectDrogue, RayToAFunnelPointHitsItWithTheConeNormal) {
  const DrogueModel model = PlainModel();
  // Half way down the funnel the radius is the mean of rim and throat radii.
  const cv::Vec3d target(0, (model.RimRadiusMm() + model.ThroatRadiusMm()) / 2, model.depth_mm / 2);
  const cv::Vec3d origin(30, -40, -1500);
  const cv::Vec3d direction = cv::normalize(target - origin);
  const DrogueHit hit = IntersectDrogue(model, origin, direction);
  ASSERT_EQ(hit.surface, DrogueSurface::kFunnel);
  EXPECT_NEAR(cv::norm(hit.point_in_drogue_mm - target), 0, 1e-9);
  EXPECT_NEAR(hit.distance_mm, cv::norm(target - origin), 1e-9);
  // The inner cone normal points towards the axis and out of the drogue (-z), unit length.
  EXPECT_NEAR(cv::norm(hit.normal_in_drogue), 1, 1e-12);
  EXPECT_LT(hit.normal_in_drogue[1], 0);
  EXPECT_LT(hit.normal_in_drogue[2], 0);
  const double slope = (model.RimRadiusMm() - model.ThroatRadiusMm()) / model.depth_mm;
  EXPECT_NEAR(hit.normal_in_drogue[2] / hit.normal_in_drogue[1], slope, 1e-12);
}

TEST(IntersectDrogue, RimAnnulusIsHitAndTheOutsideIsMissed) {
  const DrogueModel model = PlainModel();
  const DrogueHit rim = IntersectDrogue(model, {110, 0, -100}, {0, 0, 1});
  ASSERT_EQ(rim.surface, DrogueSurface::kRimAnnulus);
  EXPECT_NEAR(rim.distance_mm, 100, kTightMm);
  EXPECT_DOUBLE_EQ(rim.albedo, model.light_albedo);
  EXPECT_EQ(IntersectDrogue(model, {model.OuterRadiusMm() + 1, 0, -100}, {0, 0, 1}).surface,
            DrogueSurface::kNone);
  // Pointing away from the drogue.
  EXPECT_EQ(IntersectDrogue(model, {0, 0, -100}, {0, 0, -1}).surface, DrogueSurface::kNone);
}

TEST(IntersectDrogue, RayFromBehindSeesTheFunnelOutsideFirst) {
  const DrogueModel model = PlainModel();
  const DrogueHit hit = IntersectDrogue(model, {0, 80, 500}, cv::normalize(cv::Vec3d(0, 0, -1)));
  ASSERT_EQ(hit.surface, DrogueSurface::kFunnel);
  EXPECT_GT(hit.normal_in_drogue[2], 0);  // turned towards the origin behind the drogue
}

TEST(DrogueAlbedo, BandsAlternateAndStrutsAreDark) {
  DrogueModel model = PlainModel();
  model.num_struts = 0;
  const double rim = model.RimRadiusMm(), k = (rim - model.ThroatRadiusMm()) / model.depth_mm;
  for (int band = 0; band < model.num_bands; ++band) {
    const double z = (band + 0.5) * model.depth_mm / model.num_bands;
    const double albedo = DrogueAlbedo(model, DrogueSurface::kFunnel, {rim - k * z, 0, z});
    EXPECT_DOUBLE_EQ(albedo, band % 2 == 0 ? model.light_albedo : model.dark_albedo) << band;
  }
  model.num_struts = 8;
  const double a = CV_PI / 8;  // the first strut, half a spacing off the x axis
  EXPECT_DOUBLE_EQ(DrogueAlbedo(model, DrogueSurface::kRimAnnulus, {110 * std::cos(a), 110 * std::sin(a), 0}),
                   model.dark_albedo);
  EXPECT_DOUBLE_EQ(DrogueAlbedo(model, DrogueSurface::kRimAnnulus, {110, 0, 0}), model.light_albedo);
}

TEST(DrogueAlbedo, TextureIsADeterministicFunctionOfThePointAndSeed) {
  DrogueModel model;
  const cv::Vec3d p(50.3, -20.7, 33.1);
  const double a = DrogueAlbedo(model, DrogueSurface::kFunnel, p);
  EXPECT_DOUBLE_EQ(a, DrogueAlbedo(model, DrogueSurface::kFunnel, p));
  // Varies over a few mm: the texture ORB needs.
  double min_albedo = 1, max_albedo = 0;
  for (int i = 0; i < 50; ++i) {
    const double v = DrogueAlbedo(model, DrogueSurface::kCouplingFace, {18 + 0.2 * i, 5, model.depth_mm});
    min_albedo = std::min(min_albedo, v);
    max_albedo = std::max(max_albedo, v);
  }
  EXPECT_GT(max_albedo - min_albedo, 0.05);
  model.texture_seed = 2;
  EXPECT_NE(a, DrogueAlbedo(model, DrogueSurface::kFunnel, p));
}

TEST(DroguePose, FacingPoseRotatesTheAxisAndPlacesTheCoupling) {
  const DrogueModel model;
  const DroguePose facing = FacingPose({10, 20, 2000});
  EXPECT_NEAR(cv::norm(AxisInLeft(facing) - cv::Vec3d(0, 0, 1)), 0, 1e-15);
  EXPECT_NEAR(cv::norm(cv::Vec3d(CouplingCenterInLeftMm(model, facing)) - cv::Vec3d(10, 20, 2120)), 0, 1e-12);
  // Yaw turns about the camera y axis: +90 deg sends the axis to +x.
  EXPECT_NEAR(cv::norm(AxisInLeft(FacingPose({0, 0, 0}, 90)) - cv::Vec3d(1, 0, 0)), 0, 1e-12);
  // Pitch +90 deg about x sends +z to -y; roll alone leaves the axis.
  EXPECT_NEAR(cv::norm(AxisInLeft(FacingPose({0, 0, 0}, 0, 90)) - cv::Vec3d(0, -1, 0)), 0, 1e-12);
  EXPECT_NEAR(cv::norm(AxisInLeft(FacingPose({0, 0, 0}, 0, 0, 37)) - cv::Vec3d(0, 0, 1)), 0, 1e-12);
  const DroguePose tilted = FacingPose({0, 0, 2000}, 15, -10, 30);
  EXPECT_NEAR(cv::determinant(tilted.rotation_left_from_drogue), 1, 1e-12);
  EXPECT_NEAR(cv::norm(cv::Vec3d(CouplingCenterInLeftMm(model, tilted)) -
                       (cv::Vec3d(0, 0, 2000) + model.depth_mm * AxisInLeft(tilted))),
              0, 1e-9);
}

TEST(DrogueModel, CheckRejectsImpossibleGeometry) {
  DrogueModel model;
  EXPECT_NO_THROW(model.Check());
  model.throat_diameter_mm = 250;
  EXPECT_THROW(model.Check(), InputError);
  model = DrogueModel();
  model.hole_diameter_mm = 70;
  EXPECT_THROW(model.Check(), InputError);
  model = DrogueModel();
  model.light_albedo = 1.5;
  try {
    model.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("light_albedo"), std::string::npos);
  }
}

TEST(DrogueAlbedo, WallTextureVariesTheDarkBandsWithinItsAmplitude) {
  DrogueModel model = PlainModel();
  model.wall_texture_albedo = 0.12;
  // The dark band next to the throat (band 3 of 4); the struts crossing it are dark too.
  const double z = 0.9 * model.depth_mm;
  const double r = model.RimRadiusMm() - (model.RimRadiusMm() - model.ThroatRadiusMm()) * 0.9;
  double low = 1, high = 0;
  for (int i = 0; i < 40; ++i) {
    const double angle = 0.01 * i;  // rad
    const double a = DrogueAlbedo(model, DrogueSurface::kFunnel,
                                  {r * std::cos(angle), r * std::sin(angle), z});
    low = std::min(low, a);
    high = std::max(high, a);
  }
  EXPECT_GE(low, model.dark_albedo - model.wall_texture_albedo - kTightMm);
  EXPECT_LE(high, model.dark_albedo + model.wall_texture_albedo + kTightMm);
  EXPECT_GT(high - low, 0.2 * model.wall_texture_albedo);  // it is textured, not plain
}

// The albedo of every stripe (mid-band) of every panel (mid-panel) of the funnel.
std::vector<std::vector<double>> PanelStripes(const DrogueModel& model) {
  const double rim = model.RimRadiusMm(), k = (rim - model.ThroatRadiusMm()) / model.depth_mm;
  const double spacing = 2 * CV_PI / model.num_struts;
  std::vector<std::vector<double>> panels;
  for (int panel = 0; panel < model.num_struts; ++panel) {
    const double a = spacing * (panel + 1);  // mid-panel: the ribs sit half a spacing off
    std::vector<double> stripes;
    for (int band = 0; band < model.num_bands; ++band) {
      const double z = (band + 0.5) * model.depth_mm / model.num_bands, r = rim - k * z;
      stripes.push_back(DrogueAlbedo(model, DrogueSurface::kFunnel, {r * std::cos(a), r * std::sin(a), z}));
    }
    panels.push_back(stripes);
  }
  return panels;
}

TEST(DrogueAlbedo, CanopyPanelsBetweenTheRibsCarryVaryingPaintStripes) {
  DrogueModel model = PlainModel();
  model.num_struts = 12;
  model.num_bands = 5;
  model.panel_pattern_seed = 7;
  const std::vector<std::vector<double>> panels = PanelStripes(model);
  std::set<double> paints;
  int striped_panels = 0, uniform_panels = 0;
  for (const std::vector<double>& stripes : panels) {
    for (const double albedo : stripes) {
      EXPECT_NE(std::find(std::begin(kCanopyPaintAlbedos), std::end(kCanopyPaintAlbedos), albedo),
                std::end(kCanopyPaintAlbedos)) << albedo;
      paints.insert(albedo);
    }
    const bool uniform = std::all_of(stripes.begin(), stripes.end(), [&](double v) { return v == stripes[0]; });
    (uniform ? uniform_panels : striped_panels) += 1;
  }
  EXPECT_EQ(paints.size(), 4u);  // white, yellow, red and black all appear
  EXPECT_GT(striped_panels, 0);
  EXPECT_GT(uniform_panels, 0);
  EXPECT_GT(std::set<std::vector<double>>(panels.begin(), panels.end()).size(), 6u);  // panels differ
  // The ribs stay dark.
  const double spacing = 2 * CV_PI / model.num_struts;
  const double z = model.depth_mm / 2, r = model.RimRadiusMm() - (model.RimRadiusMm() - model.ThroatRadiusMm()) / 2;
  EXPECT_DOUBLE_EQ(DrogueAlbedo(model, DrogueSurface::kFunnel,
                                {r * std::cos(spacing / 2), r * std::sin(spacing / 2), z}),
                   model.dark_albedo);
  model.panel_pattern_seed = 8;
  EXPECT_NE(PanelStripes(model), panels);  // another seed, another canopy
}

TEST(IntersectBore, RayDownTheAxisMeetsTheBottomLitBySunAlongTheAxisOnly) {
  DrogueModel model = PlainModel();
  model.bore_depth_mm = 40;
  const cv::Vec3d entry(3, 0, model.depth_mm);
  const BoreHit straight = IntersectBore(model, entry, {0, 0, 1}, {0, 0, -1});
  EXPECT_NEAR(straight.point_in_drogue_mm[2], model.depth_mm + 40, 1e-9);
  EXPECT_TRUE(straight.lit);
  // A 45 deg light: the bottom point sees the face plane 40 mm over, outside the 15 mm hole.
  EXPECT_FALSE(IntersectBore(model, entry, {0, 0, 1}, cv::normalize(cv::Vec3d(1, 0, -1))).lit);
  // A steep ray hits the wall (radius 15 mm) with the inward normal.
  const BoreHit wall = IntersectBore(model, entry, cv::normalize(cv::Vec3d(1, 0, 1)), {0, 0, -1});
  EXPECT_NEAR(std::hypot(wall.point_in_drogue_mm[0], wall.point_in_drogue_mm[1]), 15, 1e-9);
  EXPECT_NEAR(wall.normal_in_drogue[0], -1, 1e-12);
  EXPECT_NEAR(wall.point_in_drogue_mm[2], model.depth_mm + 12, 1e-9);
}

TEST(DrogueModel, CheckRejectsAppearanceOptionsOutOfRange) {
  for (const auto& set : std::vector<std::function<void(DrogueModel&)>>{
           [](DrogueModel& m) { m.coupling_specular = 1.5; },
           [](DrogueModel& m) { m.canopy_roughness = 0; },
           [](DrogueModel& m) { m.coupling_bevel_deg = 70; },
           [](DrogueModel& m) { m.bore_depth_mm = -1; },
           [](DrogueModel& m) { m.bore_albedo = 2; },
           [](DrogueModel& m) { m.panel_pattern_seed = 3; m.num_struts = 0; }}) {
    DrogueModel model;
    set(model);
    EXPECT_THROW(model.Check(), InputError);
  }
}

}  // namespace
}  // namespace drogue
