// Collision checks against hand geometry: box-box and cylinder-box
// clearances and penetration depths, and a link that sweeps through a thin
// object between two instants at which it is clear.

#include "furrow/plant/collision.h"

#include <gtest/gtest.h>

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
// meets the plate, (0.49 - 0.05) / 1 of the way.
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

}  // namespace
}  // namespace furrow
