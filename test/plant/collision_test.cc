// Collision checks against hand geometry: box-box and cylinder-box
// clearances and penetration depths, and a link that sweeps through a thin
// object between two instants at which it is clear.

#include "furrow/plant/collision.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "furrow/core/error.h"

namespace furrow {
namespace {

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  return t;
}

TEST(CollisionTest, BoxBoxClearanceAndDepth) {
  const CollisionWorld world({CollisionShape::Box("cage", {1, 1, 1}, At(0, 0, 0))});
  // 3 m apart centre to centre: 2 m of clearance face to face.
  const CollisionCheck apart =
      world.Check({CollisionShape::Box("body", {1, 1, 1}, At(3, 0, 0))});
  EXPECT_TRUE(apart.contacts.empty());
  EXPECT_NEAR(apart.clearance_m, 2.0, 1e-6);
  // Diagonal: the nearest points are the edges, (1.5 - 0.5) * sqrt(2) apart.
  const CollisionCheck diag =
      world.Check({CollisionShape::Box("body", {1, 1, 1}, At(1.5, 1.5, 0))});
  EXPECT_NEAR(diag.clearance_m, std::sqrt(2.0) * 0.5, 1e-6);
  // Overlapping by 0.2 m along x.
  const CollisionCheck hit =
      world.Check({CollisionShape::Box("body", {1, 1, 1}, At(0.8, 0.1, 0.0))});
  ASSERT_EQ(hit.contacts.size(), 1u);
  EXPECT_EQ(hit.contacts[0].robot, 0u);
  EXPECT_EQ(hit.contacts[0].object, 0u);
  EXPECT_NEAR(hit.contacts[0].depth_m, 0.2, 1e-3);
  EXPECT_NEAR(hit.max_depth_m(), 0.2, 1e-3);
}

TEST(CollisionTest, CylinderBoxClearanceAndDepth) {
  // A door pole of radius 0.1 m, 2 m tall, at the origin.
  const CollisionWorld world(
      {CollisionShape::Cylinder("pole", 0.1, 2.0, At(0, 0, 1.0)),
       CollisionShape::Box("wall", {0.1, 4.0, 1.0}, At(-3, 0, 0.5))});
  // A link (1 m cube) whose face is at x = 0.2: 0.1 m from the pole, 3.2 m
  // from the wall's face.
  const CollisionCheck near =
      world.Check({CollisionShape::Box("arm", {1, 1, 1}, At(0.7, 0, 1.0))});
  EXPECT_TRUE(near.contacts.empty());
  EXPECT_NEAR(near.clearance_m, 0.1, 1e-6);
  EXPECT_EQ(near.clearance_object, 0u);
  // Face at x = 0.05: 0.05 m into the pole.
  const CollisionCheck into =
      world.Check({CollisionShape::Box("arm", {1, 1, 1}, At(0.55, 0, 1.0))});
  ASSERT_EQ(into.contacts.size(), 1u);
  EXPECT_EQ(into.contacts[0].object, 0u);
  EXPECT_NEAR(into.contacts[0].depth_m, 0.05, 1e-3);
  // Above the pole's top (z = 2): clear by 0.3 m.
  const CollisionCheck above =
      world.Check({CollisionShape::Box("arm", {0.2, 0.2, 0.2}, At(0, 0, 2.4))});
  EXPECT_TRUE(above.contacts.empty());
  EXPECT_NEAR(above.clearance_m, 0.3, 1e-6);
}

// A 0.1 m link moving 1 m in one interval passes through a 0.02 m plate:
// clear at both instants, caught by the sweep at the time its leading face
// meets the plate, (0.49 - 0.05) / 1 of the way, with the depth it reaches
// on the way.
TEST(CollisionTest, ASweptLinkIsCaughtBetweenInstants) {
  const CollisionWorld world({CollisionShape::Box("plate", {0.02, 1, 1}, At(0.5, 0, 0))});
  const std::vector<CollisionShape> from = {
      CollisionShape::Box("outlet", {0.1, 0.1, 0.1}, At(0, 0, 0))};
  const std::vector<CollisionShape> to = {
      CollisionShape::Box("outlet", {0.1, 0.1, 0.1}, At(1, 0, 0))};
  EXPECT_TRUE(world.Check(from).contacts.empty());
  EXPECT_TRUE(world.Check(to).contacts.empty());
  const CollisionSweep s = world.Sweep(from, to, 200);
  EXPECT_TRUE(s.contact);
  EXPECT_NEAR(s.time_fraction, 0.44, 0.01);
  EXPECT_EQ(s.object, 0u);
  // Deepest when the cube is centred on the plate: the cube's 0.1 m less
  // the plate's 0.02 m, halved, plus the plate (0.06 m to push it out
  // along x); the instants checked are 1/199 m apart.
  EXPECT_NEAR(s.max_depth_m, 0.06, 0.005);
  // Moving alongside the plate instead: no contact.
  const std::vector<CollisionShape> beside = {
      CollisionShape::Box("outlet", {0.1, 0.1, 0.1}, At(1, 0, 0.8))};
  const std::vector<CollisionShape> start = {
      CollisionShape::Box("outlet", {0.1, 0.1, 0.1}, At(0, 0, 0.8))};
  EXPECT_FALSE(world.Sweep(start, beside, 200).contact);
}

TEST(CollisionTest, ShapesOfNoSizeAreRejected) {
  EXPECT_THROW(CollisionWorld({CollisionShape::Box("flat", {1, 0, 1}, At(0, 0, 0))}),
               ArgumentError);
  const CollisionWorld world({});
  EXPECT_THROW(world.Check({CollisionShape::Cylinder("c", -0.1, 1, At(0, 0, 0))}),
               ArgumentError);
  EXPECT_EQ(world.Check({CollisionShape::Box("b", {1, 1, 1}, At(0, 0, 0))}).clearance_m,
            std::numeric_limits<double>::infinity());
}


// The cage row in 3-D: a 2-cage row along +x with the wall at y = 0 and
// the cages to its right (y < 0), 0.9 m high and 0.8 m deep.
TEST(WorldObstaclesTest, CagesWallsAndPolesWhereTheRowPutsThem) {
  CageRowSpec spec;
  spec.num_cages = 2;
  spec.cage_length_m = 1.0;
  spec.cage_height_m = 0.9;
  spec.cage_depth_m = 0.8;
  const World w = GenerateCageRow(spec);
  const std::vector<CollisionShape> obstacles = WorldObstacles(w);
  ASSERT_EQ(obstacles.size(), 2u + 1u + 4u);  // cages, the wall, four poles
  EXPECT_EQ(obstacles[0].name, "cage 1");
  EXPECT_LT((obstacles[1].pose.translation() - Eigen::Vector3d(1.5, -0.4, 0.45)).norm(), 1e-12);
  EXPECT_EQ(obstacles[1].size, Eigen::Vector3d(1.0, 0.8, 0.9));
  EXPECT_EQ(obstacles[2].name, "wall 0");
  EXPECT_EQ(obstacles[3].kind, CollisionShape::Kind::kCylinder);

  const CollisionWorld world(obstacles);
  // An outlet 5 cm above cage 2's top, over its middle: clear by 0.05 m
  // (the wall's top, 1.2 m, is off to the side).
  const CollisionCheck over = world.Check(
      {CollisionShape::Box("outlet", {0.05, 0.05, 0.05}, At(1.5, -0.3, 0.9 + 0.05 + 0.025))});
  EXPECT_TRUE(over.contacts.empty());
  EXPECT_NEAR(over.clearance_m, 0.05, 1e-6);
  EXPECT_EQ(obstacles[over.clearance_object].name, "cage 2");
  // The same outlet 10 cm lower is 5 cm into the cage top.
  const CollisionCheck into = world.Check(
      {CollisionShape::Box("outlet", {0.05, 0.05, 0.05}, At(1.5, -0.3, 0.9 - 0.05 + 0.025))});
  ASSERT_EQ(into.contacts.size(), 1u);
  EXPECT_EQ(obstacles[into.contacts[0].object].name, "cage 2");
  EXPECT_NEAR(into.contacts[0].depth_m, 0.05, 1e-3);
}

// The broad phase (pairs nearest first by their bounding boxes, pruned by
// the clearance found so far) gives the answer of every pair checked on its
// own: random boxes and cylinders, turned every way, against a two-sided
// barn, by the full check and by one check per pair.
TEST(CollisionWorldTest, PrunedCheckEqualsEveryPairOnItsOwn) {
  CageRowSpec spec;
  spec.num_cages = 4;
  spec.double_sided = true;
  spec.lane_width_m = 1.6;
  spec.second_row_cage_height_m = 1.05;
  const std::vector<CollisionShape> objects = WorldObstacles(GenerateCageRow(spec));
  const CollisionWorld world(objects);
  std::vector<CollisionWorld> single;
  for (const CollisionShape& o : objects) single.emplace_back(std::vector<CollisionShape>{o});
  std::uint64_t seed = 12345;
  auto uniform = [&seed](double lo, double hi) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  int with_contacts = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<CollisionShape> robot;
    for (int i = 0; i < 5; ++i) {
      Eigen::Isometry3d p = At(uniform(-1, 5), uniform(0.0, 1.6), uniform(0.1, 1.4));
      p.rotate(Eigen::AngleAxisd(uniform(-3, 3), Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1),
                                                                  uniform(0.1, 1)).normalized()));
      robot.push_back(i % 2 == 0
                          ? CollisionShape::Box("b" + std::to_string(i),
                                                {uniform(0.02, 0.5), uniform(0.02, 0.5), uniform(0.02, 0.5)}, p)
                          : CollisionShape::Cylinder("c" + std::to_string(i), uniform(0.01, 0.2),
                                                     uniform(0.05, 0.6), p));
    }
    const std::size_t first_arm = 2;
    const CollisionCheck all = world.Check(robot, first_arm);
    double clearance = std::numeric_limits<double>::infinity();
    double arm_clearance = std::numeric_limits<double>::infinity();
    std::vector<std::pair<std::size_t, std::size_t>> contacts;
    for (std::size_t i = 0; i < robot.size(); ++i) {
      for (std::size_t k = 0; k < objects.size(); ++k) {
        const CollisionCheck one = single[k].Check({robot[i]});
        if (!one.contacts.empty()) {
          contacts.emplace_back(i, k);
          continue;
        }
        clearance = std::min(clearance, one.clearance_m);
        if (i >= first_arm) arm_clearance = std::min(arm_clearance, one.clearance_m);
      }
    }
    ASSERT_EQ(all.contacts.size(), contacts.size()) << trial;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      EXPECT_EQ(all.contacts[c].robot, contacts[c].first);
      EXPECT_EQ(all.contacts[c].object, contacts[c].second);
    }
    with_contacts += contacts.empty() ? 0 : 1;
    EXPECT_EQ(all.clearance_m, clearance) << trial;
    EXPECT_EQ(all.arm_clearance_m, arm_clearance) << trial;
  }
  EXPECT_GT(with_contacts, 5);  // the trials include contacts and clear ones
  EXPECT_LT(with_contacts, 50);
}

}  // namespace
}  // namespace furrow
