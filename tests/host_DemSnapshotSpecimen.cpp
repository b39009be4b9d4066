/// \file host_DemSnapshotSpecimen.cpp
/// \brief The snapshot of one specimen of a batch (dem_snapshot_of_specimen): its grains in
///        order, the contacts among them renumbered, its walls; other specimens' grains,
///        contacts and walls left out; a specimen without grains refused.
#include <gtest/gtest.h>

#include "host/common/Error.hpp"
#include "host/dem/DemSnapshot.hpp"

namespace {

using namespace grainlab;

TEST(DemSnapshotSpecimen, one_specimen_keeps_its_grains_contacts_and_walls) {
  dem::DemSnapshotData all;
  all.time = 1.5;
  all.step = 7;
  // Grains 0, 2, 3 in specimen 1; 1 and 4 in specimen 0.
  all.grains.specimen = {1, 0, 1, 1, 0};
  for (int g = 0; g < 5; ++g) {
    all.grains.position.push_back({double(g), 0, 0});
    all.grains.velocity.push_back({0, double(g), 0});
    all.grains.angular_velocity.push_back({0, 0, 0});
    all.grains.force.push_back({0, 0, double(g)});
    all.grains.torque.push_back({0, 0, 0});
    all.grains.orientation.push_back({1, 0, 0, 0});
    all.grains.morphology.push_back(g % 2);
    all.grains.material.push_back(0);
    all.grains.flags.push_back(0);
  }
  // Contacts (0,2) and (2,3) in specimen 1, (1,4) in specimen 0.
  all.contacts.first = {0, 1, 2};
  all.contacts.second = {2, 4, 3};
  all.contacts.node_count = {3, 4, 5};
  for (int c = 0; c < 3; ++c) {
    all.contacts.force.push_back({double(c), 0, 0});
    all.contacts.point.push_back({0, 0, 0});
    all.contacts.normal.push_back({1, 0, 0});
    all.contacts.elastic_energy.push_back(c);
    all.contacts.shift.push_back({0, 0, 0});
  }
  all.wall_specimen = {0, 1};
  all.wall_point = {{0, 0, 0}, {9, 9, 9}};
  all.wall_normal = {{0, 0, 1}, {0, 0, -1}};
  all.wall_force = {{0, 0, -1}, {0, 0, 2}};
  const dem::DemSnapshotData one = dem::dem_snapshot_of_specimen(all, 1);
  EXPECT_EQ(one.time, 1.5);
  EXPECT_EQ(one.step, 7);
  ASSERT_EQ(one.grains.position.size(), 3u);
  EXPECT_EQ(one.grains.position[1][0], 2.0);  // grain 2 of the batch, in order
  EXPECT_EQ(one.grains.force[2][2], 3.0);     // grain 3
  EXPECT_EQ(one.grains.specimen, (std::vector<int>{1, 1, 1}));
  ASSERT_EQ(one.contacts.first.size(), 2u);
  EXPECT_EQ(one.contacts.first, (std::vector<int>{0, 1}));   // (0,2) -> (0,1), (2,3) -> (1,2)
  EXPECT_EQ(one.contacts.second, (std::vector<int>{1, 2}));
  EXPECT_EQ(one.contacts.node_count, (std::vector<int>{3, 5}));
  EXPECT_EQ(one.contacts.elastic_energy[1], 2.0);
  ASSERT_EQ(one.wall_point.size(), 1u);
  EXPECT_EQ(one.wall_point[0][0], 9.0);
  EXPECT_EQ(one.wall_force[0][2], 2.0);
  EXPECT_THROW(dem::dem_snapshot_of_specimen(all, 5), Error);
}

}  // namespace
