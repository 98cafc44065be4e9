// Contact detection against an all-pairs serial reference: the same contacts in key order with
// the same geometry, each grain's incidence list, on random and adversarial inputs; bitwise
// equal between backends.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "backends.hpp"
#include "contact_fixtures.hpp"
#include "kernels/contact_detection.hpp"

namespace {

using grt::test::HostContacts;
using grt::test::HostGrains;
using grt::test::random_grains;

struct ReferenceContact {
  int first, second;
  double nx, ny, gap, w;
  std::int64_t key() const { return grt::contact_key(first, second); }
};

// Reference: every pair i < j and every wall, by the documented formulas (pairs tested on
// squared distances, as documented), sorted by key.
std::vector<ReferenceContact> reference_contacts(const HostGrains& g, const grt::DetectionSettings& s) {
  std::vector<ReferenceContact> r;
  const int n = g.size();
  auto inv_mass = [&](int i) { return HostGrains::inv_mass_per_kg(g.d[i]); };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j];
      const double dist = std::sqrt(dx * dx + dy * dy);
      const double gap = dist - 0.5 * (g.d[i] + g.d[j]);
      const double reach = 0.5 * (g.d[i] + g.d[j]) + s.alert_distance_m;
      if (dx * dx + dy * dy >= reach * reach) continue;
      const bool same_point = dist == 0.0;
      r.push_back({i, j, same_point ? 0.0 : dx / dist, same_point ? 1.0 : dy / dist, gap, inv_mass(i) + inv_mass(j)});
    }
    const double radius = 0.5 * g.d[i];
    const double wall_gap[4] = {g.x[i] - radius, s.width_m - g.x[i] - radius, g.y[i] - radius,
                                s.height_m - g.y[i] - radius};
    const double wall_normal[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int w = 0; w < 4; ++w)
      if (wall_gap[w] < s.alert_distance_m)
        r.push_back({i, grt::wall_code(w), wall_normal[w][0], wall_normal[w][1], wall_gap[w], inv_mass(i)});
  }
  std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.key() < b.key(); });
  return r;
}

// Incidence reference: contacts of each grain by increasing index, coded c / −1−c.
std::vector<std::vector<int>> reference_incidence(const std::vector<ReferenceContact>& contacts, int n) {
  std::vector<std::vector<int>> by_grain(n);
  for (int c = 0; c < int(contacts.size()); ++c) {
    by_grain[contacts[c].first].push_back(c);
    if (!grt::is_wall(contacts[c].second)) by_grain[contacts[c].second].push_back(-1 - c);
  }
  return by_grain;
}

template <class Space>
void expect_matches_reference(const HostGrains& g, const grt::DetectionSettings& s) {
  const auto expected = reference_contacts(g, s);
  const auto detected = grt::test::detect<Space>(g, s);
  const HostContacts got = grt::test::to_host(detected.contacts);
  ASSERT_EQ(got.first.size(), expected.size());
  // Same formulas in double; a contracted multiply-add may differ in the last bits.
  const double scale = g.largest_diameter() + s.width_m + s.height_m;
  const double tolerance = 8 * std::numeric_limits<grt::Real>::epsilon();
  for (std::size_t c = 0; c < expected.size(); ++c) {
    const auto& e = expected[c];
    ASSERT_EQ(got.first[c], e.first) << "contact " << c;
    ASSERT_EQ(got.second[c], e.second) << "contact " << c;
    EXPECT_EQ(got.key[c], e.key());
    EXPECT_NEAR(got.normal_x[c], e.nx, tolerance);
    EXPECT_NEAR(got.normal_y[c], e.ny, tolerance);
    EXPECT_NEAR(got.gap_m[c], e.gap, tolerance * scale);
    EXPECT_NEAR(got.inv_mass_sum[c], e.w, tolerance * e.w);
  }
  const auto incidence = reference_incidence(expected, g.size());
  ASSERT_EQ(int(got.owned_offset.size()), g.size() + 1);
  for (int i = 0; i < g.size(); ++i) {
    for (int c = got.owned_offset[i]; c < got.owned_offset[i + 1]; ++c) EXPECT_EQ(got.first[c], i);
    const std::vector<int> listed(got.incident.begin() + got.incident_offset[i],
                                  got.incident.begin() + got.incident_offset[i + 1]);
    EXPECT_EQ(listed, incidence[i]) << "grain " << i;
  }
}

// Random positions, overlaps allowed, diameters d0·[0.8, 1.2].

grt::DetectionSettings box(double width, double height, double alert) {
  return {width, height, alert};
}

}  // namespace

template <class Space>
class ContactDetection : public ::testing::Test {};
TYPED_TEST_SUITE(ContactDetection, grt::test::ExecutionSpaces);

TYPED_TEST(ContactDetection, RandomPolydisperseGrainsMatchReference) {
  const double d0 = 1e-3;
  expect_matches_reference<TypeParam>(random_grains(3000, 0.05, 0.06, d0, 3), box(0.05, 0.06, 0.1 * d0));
}

TYPED_TEST(ContactDetection, DensePackingMatchesReference) {
  // A square lattice at spacing d: every grain touches its four neighbours (gap 0 up to
  // rounding), and the alert distance takes in the diagonals too.
  HostGrains g;
  const double d = 1e-3;
  for (int row = 0; row < 30; ++row)
    for (int col = 0; col < 30; ++col) g.add((col + 0.5) * d, (row + 0.5) * d, d);
  expect_matches_reference<TypeParam>(g, box(30 * d, 30 * d, 0.5 * d));
}

TYPED_TEST(ContactDetection, AdversarialInputs) {
  const double d = 0.1;
  const auto s = box(1.0, 1.0, 0.05);  // cells of d + alert = 0.15: 6×6 cells of 1/6
  expect_matches_reference<TypeParam>({}, s);
  HostGrains single;
  single.add(0.5, 0.5, d);
  expect_matches_reference<TypeParam>(single, s);  // no contact at all

  HostGrains walls;  // touching each wall exactly, in corners, and just beyond the alert distance
  walls.add(0.05, 0.5, d), walls.add(0.95, 0.3, d), walls.add(0.4, 0.05, d), walls.add(0.6, 0.95, d);
  walls.add(0.05, 0.05, d), walls.add(0.95, 0.95, d), walls.add(0.5, 0.1 + 1e-9, d);
  walls.add(0.02, 0.7, d), walls.add(1.01, 0.2, d);  // overlapping a wall, centre outside the box
  expect_matches_reference<TypeParam>(walls, s);

  HostGrains on_edges;  // centres on cell edges (multiples of 1/6) and pairs across them
  for (int k = 1; k < 6; ++k) on_edges.add(k / 6.0, 0.5, d), on_edges.add(k / 6.0 + 0.09, 0.5 + 0.05, d);
  expect_matches_reference<TypeParam>(on_edges, s);

  HostGrains same_point;  // coincident grains: normal (0, 1) by convention
  same_point.add(0.3, 0.3, d), same_point.add(0.3, 0.3, d), same_point.add(0.3, 0.3, 0.5 * d);
  expect_matches_reference<TypeParam>(same_point, s);
}

TYPED_TEST(ContactDetection, AllGrainsInOneCell) {
  // One cell for the whole box: every grain sees every other, listed in reverse position order.
  HostGrains g;
  for (int i = 0; i < 200; ++i) g.add(0.5 + 0.4 * std::cos(0.1 * i) * (200 - i) / 200.0, 0.5 + 0.001 * i, 0.02);
  expect_matches_reference<TypeParam>(g, box(1.0, 1.0, 0.98));
}

TYPED_TEST(ContactDetection, GrainsWithMoreNeighboursThanTheWorkspaceKeeps) {
  // A tight cluster of 40 grains (each in contact with all others: more than the workspace
  // keeps, so those grains search their block again) among dilute ones that keep theirs.
  auto g = random_grains(1500, 0.05, 0.05, 1e-3, 11);
  static_assert(grt::DetectionWorkspace<Kokkos::HostSpace>::capacity < 39);
  for (int i = 0; i < 40; ++i) g.add(0.02 + 1e-4 * std::cos(i), 0.03 + 1e-4 * std::sin(1.7 * i), 1e-3);
  expect_matches_reference<TypeParam>(g, box(0.05, 0.05, 0.1e-3));
}

// key_first and key_second invert contact_key, for pairs and for wall codes.
static_assert(grt::key_first(grt::contact_key(123456, 654321)) == 123456);
static_assert(grt::key_second(grt::contact_key(123456, 654321)) == 654321);
static_assert(grt::key_first(grt::contact_key(2147483647, grt::wall_code(3))) == 2147483647);
static_assert(grt::key_second(grt::contact_key(2147483647, grt::wall_code(3))) == grt::wall_code(3));

TEST(ContactDetectionDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  const double d0 = 1e-3;
  const auto g = random_grains(100000, 0.3, 0.3, d0, 17);
  const auto s = box(0.3, 0.3, 0.2 * d0);
  const auto a = grt::test::to_host(grt::test::detect<grt::test::SerialSpace>(g, s).contacts);
  const auto b = grt::test::to_host(grt::test::detect<grt::test::DefaultSpace>(g, s).contacts);
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.incident, b.incident);
  EXPECT_EQ(a.incident_offset, b.incident_offset);
  EXPECT_EQ(a.normal_x, b.normal_x);
  EXPECT_EQ(a.normal_y, b.normal_y);
  EXPECT_EQ(a.gap_m, b.gap_m);
  EXPECT_EQ(a.inv_mass_sum, b.inv_mass_sum);
}

TYPED_TEST(ContactDetection, ReusedViewsGiveTheSameContacts) {
  // Detecting into a record that already holds a larger contact set must not leave any of it.
  const double d0 = 1e-3;
  const auto dense = random_grains(2000, 0.02, 0.02, d0, 5);
  const auto sparse = random_grains(2000, 0.2, 0.2, d0, 6);
  auto fresh = grt::test::detect<TypeParam>(sparse, box(0.2, 0.2, 0.1 * d0));
  auto reused = grt::test::detect<TypeParam>(dense, box(0.02, 0.02, 0.1 * d0));
  // The same workspace for both: what the dense packing's counting pass kept must not leak.
  grt::DetectionWorkspace<typename TypeParam::memory_space> workspace;
  grt::detect_contacts<TypeParam>(reused.grains, reused.bins, box(0.02, 0.02, 0.1 * d0), reused.contacts, workspace);
  reused.grains = fresh.grains;
  reused.bins = fresh.bins;
  grt::detect_contacts<TypeParam>(reused.grains, reused.bins, box(0.2, 0.2, 0.1 * d0), reused.contacts, workspace);
  const auto a = grt::test::to_host(fresh.contacts), b = grt::test::to_host(reused.contacts);
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.incident, b.incident);
  EXPECT_EQ(a.gap_m, b.gap_m);
}
