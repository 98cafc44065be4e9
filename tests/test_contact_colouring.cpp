// Contact colouring: a valid colouring (no two contacts of a colour share a grain), the
// documented rules reproduced by a serial reference (afresh and from a carried-over start), the
// CSR by colour, and bitwise equality between backends.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>
#include <set>
#include <vector>

#include "backends.hpp"
#include "contact_fixtures.hpp"
#include "kernels/contact_colouring.hpp"

namespace {

using grt::test::HostContacts;
using grt::test::HostGrains;
using grt::test::random_grains;

struct HostColouring {
  int colour_count = 0, rounds = 0;
  std::vector<int> colour, offset, by_colour;
};

template <class Mem>
HostColouring host_colouring(const grt::ContactColouring<Mem>& colouring, int count) {
  HostColouring h;
  h.colour_count = colouring.colour_count;
  h.rounds = colouring.rounds;
  h.colour = grt::test::to_host_vector(colouring.colour, count);
  h.offset = grt::test::to_host_vector(colouring.colour_offset, colouring.colour_count + 1);
  h.by_colour = grt::test::to_host_vector(colouring.colour_contact, count);
  return h;
}

template <class Space>
HostColouring colour_on(const HostGrains& g, const grt::DetectionSettings& b, HostContacts& contacts) {
  const auto d = grt::test::detect<Space>(g, b);
  grt::ContactColouring<typename Space::memory_space> colouring;
  grt::colour_contacts<Space>(d.contacts, colouring);
  contacts = grt::test::to_host(d.contacts);
  return host_colouring(colouring, d.contacts.count);
}

// Contacts sharing a grain with c, from the contacts' members.
std::vector<std::vector<int>> adjacency(const HostContacts& k) {
  std::vector<std::vector<int>> of_grain(k.owned_offset.size() - 1), adjacent(k.key.size());
  for (int c = 0; c < int(k.key.size()); ++c) {
    of_grain[k.first[c]].push_back(c);
    if (!grt::is_wall(k.second[c])) of_grain[k.second[c]].push_back(c);
  }
  for (const auto& list : of_grain)
    for (int c : list)
      for (int d : list)
        if (d != c) adjacent[c].push_back(d);
  return adjacent;
}

// The serial reference of the documented rules: rounds in which every uncoloured contact
// proposes a colour of its palette 0 .. (neighbours) that its coloured neighbours do not have,
// the one numbered hash(hash(key) + round) modulo their number, and keeps it unless an
// uncoloured neighbour of higher priority, (hash(key), index), proposed the same; then the
// colours that occur are renumbered. With a start, a contact starts with its start colour unless
// an adjacent contact of higher priority has the same one.
std::vector<int> reference_colours(const HostContacts& k, int& rounds, const std::vector<int>& start = {}) {
  const auto adjacent = adjacency(k);
  const int n = int(k.key.size());
  auto outranks = [&](int d, int c) {
    const auto hd = grt::colouring_hash(k.key[d]), hc = grt::colouring_hash(k.key[c]);
    return hd > hc || (hd == hc && d > c);
  };
  std::vector<int> colour(n, -1);
  for (int c = 0; c < int(start.size()); ++c) {
    colour[c] = start[c];
    for (int d : adjacent[c])
      if (start[d] == start[c] && outranks(d, c)) colour[c] = -1;
  }
  int left = int(std::count(colour.begin(), colour.end(), -1));
  for (rounds = 0; left > 0; ++rounds) {
    std::vector<int> proposal = colour;
    for (int c = 0; c < n; ++c) {
      if (colour[c] >= 0) continue;
      std::set<int> taken;
      for (int d : adjacent[c])
        if (colour[d] >= 0) taken.insert(colour[d]);
      std::vector<int> free;
      for (int colour_index = 0; colour_index <= int(adjacent[c].size()); ++colour_index)
        if (!taken.count(colour_index)) free.push_back(colour_index);
      const auto pick = grt::colouring_hash(std::int64_t(grt::colouring_hash(k.key[c]) + std::uint64_t(rounds)));
      proposal[c] = free[pick % free.size()];
    }
    std::vector<int> next = colour;
    for (int c = 0; c < n; ++c) {
      if (colour[c] >= 0) continue;
      bool keeps = true;
      for (int d : adjacent[c])
        if (colour[d] < 0 && proposal[d] == proposal[c] && outranks(d, c)) keeps = false;
      if (keeps) next[c] = proposal[c], --left;
    }
    colour = next;
  }
  // The colours that occur, numbered consecutively in their order.
  const std::set<int> used(colour.begin(), colour.end());
  for (int& c : colour) c = int(std::distance(used.begin(), used.find(c)));
  return colour;
}

void expect_valid(const HostColouring& h, const HostContacts& k) {
  const auto adjacent = adjacency(k);
  std::size_t most_adjacent = 0;
  for (int c = 0; c < int(k.key.size()); ++c) {
    for (int d : adjacent[c]) EXPECT_NE(h.colour[c], h.colour[d]) << "contacts " << c << ", " << d;
    most_adjacent = std::max(most_adjacent, adjacent[c].size());
  }
  EXPECT_LE(h.colour_count, int(most_adjacent) + 1);
  // The CSR by colour lists every contact once, under its colour, by increasing index.
  ASSERT_EQ(int(h.offset.size()), h.colour_count + 1);
  EXPECT_EQ(h.offset.back(), int(k.key.size()));
  for (int colour = 0; colour < h.colour_count; ++colour) {
    EXPECT_LT(h.offset[colour], h.offset[colour + 1]) << "colour " << colour << " is empty";
    for (int p = h.offset[colour]; p < h.offset[colour + 1]; ++p) {
      EXPECT_EQ(h.colour[h.by_colour[p]], colour);
      if (p > h.offset[colour]) {
        EXPECT_LT(h.by_colour[p - 1], h.by_colour[p]);
      }
    }
  }
}

template <class Space>
void expect_valid_and_as_documented(const HostGrains& g, const grt::DetectionSettings& b) {
  HostContacts k;
  const auto h = colour_on<Space>(g, b, k);
  int rounds = 0;
  EXPECT_EQ(h.colour, reference_colours(k, rounds));
  EXPECT_EQ(h.rounds, rounds);
  expect_valid(h, k);
}

/// A dense random packing coloured afresh, then its grains moved a little and detected again:
/// the second step's contacts and the first's colouring, carried over to them by key.
template <class Space>
struct SecondStep {
  using Mem = typename Space::memory_space;
  grt::test::Detected<Space> first, second;
  grt::ContactColouring<Mem> first_colouring;
  Kokkos::View<int*, Mem> start;

  explicit SecondStep(double shift_d) {
    const double d0 = 1e-3;
    auto g = random_grains(4000, 0.04, 0.04, d0, 23);
    const grt::DetectionSettings b{0.04, 0.04, 0.2 * d0};
    first = grt::test::detect<Space>(g, b);
    grt::colour_contacts<Space>(first.contacts, first_colouring);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> shift(-shift_d * d0, shift_d * d0);
    for (int i = 0; i < g.size(); ++i) g.x[i] += shift(rng), g.y[i] += shift(rng);
    second = grt::test::detect<Space>(g, b);
    grt::carry_over_by_key<Space>(first.contacts, first_colouring.colour, second.contacts, start, -1, "start");
  }
};

}  // namespace

template <class Space>
class ContactColouring : public ::testing::Test {};
TYPED_TEST_SUITE(ContactColouring, grt::test::ExecutionSpaces);

TYPED_TEST(ContactColouring, RandomContactsAreColouredAsDocumented) {
  const double d0 = 1e-3;
  expect_valid_and_as_documented<TypeParam>(random_grains(3000, 0.05, 0.05, d0, 8), {0.05, 0.05, 0.1 * d0});
}

TYPED_TEST(ContactColouring, AdversarialContactSets) {
  const double d = 1e-3;
  expect_valid_and_as_documented<TypeParam>({}, {0.01, 0.01, 0.1 * d});  // no contacts

  HostGrains star;  // sixteen contacts share the big grain: at least sixteen colours
  star.add(5e-3, 5e-3, 4 * d);
  for (int k = 0; k < 16; ++k)
    star.add(5e-3 + 2.5 * d * std::cos(2 * grt::pi * k / 16), 5e-3 + 2.5 * d * std::sin(2 * grt::pi * k / 16), d);
  HostContacts k;
  EXPECT_GE(colour_on<TypeParam>(star, {0.01, 0.01, 0.1 * d}, k).colour_count, 16);
  expect_valid_and_as_documented<TypeParam>(star, {0.01, 0.01, 0.1 * d});

  HostGrains crowded;  // eighty contacts on one grain: palettes wider than one 64-colour window
  crowded.add(50e-3, 50e-3, 30 * d);
  for (int k = 0; k < 80; ++k)
    crowded.add(50e-3 + 15.5 * d * std::cos(2 * grt::pi * k / 80), 50e-3 + 15.5 * d * std::sin(2 * grt::pi * k / 80),
                d);
  EXPECT_GE(colour_on<TypeParam>(crowded, {0.1, 0.1, 0.1 * d}, k).colour_count, 80);
  expect_valid_and_as_documented<TypeParam>(crowded, {0.1, 0.1, 0.1 * d});

  HostGrains walls_only;  // grains in the corners: wall contacts of one grain share it
  walls_only.add(0.5 * d, 0.5 * d, d), walls_only.add(10e-3 - 0.5 * d, 10e-3 - 0.5 * d, d);
  expect_valid_and_as_documented<TypeParam>(walls_only, {0.01, 0.01, 0.1 * d});

  HostGrains lattice;  // a dense square lattice at contact
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 20; ++col) lattice.add((col + 0.5) * d, (row + 0.5) * d, d);
  expect_valid_and_as_documented<TypeParam>(lattice, {20 * d, 20 * d, 0.1 * d});
}

// From step to step, the contacts that persist keep their colour classes (two of them share a
// colour after if and only if they did before) and only the new ones are coloured, in fewer
// rounds than a fresh colouring; the result is the documented rules' with that start.
TYPED_TEST(ContactColouring, CarriedColoursAreKeptAndOnlyNewContactsColoured) {
  SecondStep<TypeParam> step(0.05);
  grt::ContactColouring<typename TypeParam::memory_space> colouring;
  grt::colour_contacts<TypeParam>(step.second.contacts, colouring, step.start);
  const int n = step.second.contacts.count;
  const auto h = host_colouring(colouring, n);
  const auto k = grt::test::to_host(step.second.contacts);
  const auto start = grt::test::to_host_vector(step.start, n);
  int rounds = 0;
  EXPECT_EQ(h.colour, reference_colours(k, rounds, start));
  EXPECT_EQ(h.rounds, rounds);
  expect_valid(h, k);
  std::vector<int> kept;
  for (int c = 0; c < n; ++c)
    if (start[c] >= 0) kept.push_back(c);
  ASSERT_GT(int(kept.size()), n / 2);
  ASSERT_LT(int(kept.size()), n);  // some contacts are new
  for (std::size_t a = 0; a < kept.size(); a += 7)
    for (std::size_t b = a + 1; b < kept.size(); b += 13)
      EXPECT_EQ(start[kept[a]] == start[kept[b]], h.colour[kept[a]] == h.colour[kept[b]]);
  EXPECT_LT(h.rounds, step.first_colouring.rounds);
}

// A start that is no colouring at all (every contact colour 0, as a tampered checkpoint might
// hold) is mended into a valid one by the documented rule.
TYPED_TEST(ContactColouring, ConflictingStartColoursAreMended) {
  SecondStep<TypeParam> step(0.0);
  Kokkos::deep_copy(step.start, 0);
  grt::ContactColouring<typename TypeParam::memory_space> colouring;
  grt::colour_contacts<TypeParam>(step.second.contacts, colouring, step.start);
  const int n = step.second.contacts.count;
  const auto h = host_colouring(colouring, n);
  const auto k = grt::test::to_host(step.second.contacts);
  int rounds = 0;
  EXPECT_EQ(h.colour, reference_colours(k, rounds, std::vector<int>(n, 0)));
  expect_valid(h, k);
}

TEST(ContactColouringDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  const double d0 = 1e-3;
  const auto g = random_grains(100000, 0.3, 0.3, d0, 19);
  HostContacts ka, kb;
  const auto a = colour_on<grt::test::SerialSpace>(g, {0.3, 0.3, 0.2 * d0}, ka);
  const auto b = colour_on<grt::test::DefaultSpace>(g, {0.3, 0.3, 0.2 * d0}, kb);
  EXPECT_EQ(a.colour, b.colour);
  EXPECT_EQ(a.by_colour, b.by_colour);
  EXPECT_EQ(a.offset, b.offset);
}
