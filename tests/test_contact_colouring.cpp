// Contact colouring: a valid colouring (no two contacts of a colour share a grain), the
// documented rules reproduced by a serial reference, the CSR by colour, and
// bitwise equality between backends.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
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

template <class Space>
HostColouring colour_on(const HostGrains& g, const grt::DetectionSettings& b, HostContacts& contacts) {
  const auto d = grt::test::detect<Space>(g, b);
  grt::ContactColouring<typename Space::memory_space> colouring;
  grt::colour_contacts<Space>(d.contacts, colouring);
  contacts = grt::test::to_host(d.contacts);
  HostColouring h;
  h.colour_count = colouring.colour_count;
  h.rounds = colouring.rounds;
  h.colour = grt::test::to_host_vector(colouring.colour, d.contacts.count);
  h.offset = grt::test::to_host_vector(colouring.colour_offset, colouring.colour_count + 1);
  h.by_colour = grt::test::to_host_vector(colouring.colour_contact, d.contacts.count);
  return h;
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
// colours that occur are renumbered.
std::vector<int> reference_colours(const HostContacts& k, int& rounds) {
  const auto adjacent = adjacency(k);
  const int n = int(k.key.size());
  std::vector<int> colour(n, -1);
  auto outranks = [&](int d, int c) {
    const auto hd = grt::colouring_hash(k.key[d]), hc = grt::colouring_hash(k.key[c]);
    return hd > hc || (hd == hc && d > c);
  };
  rounds = 0;
  for (int left = n; left > 0; ++rounds) {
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

template <class Space>
void expect_valid_and_as_documented(const HostGrains& g, const grt::DetectionSettings& b) {
  HostContacts k;
  const auto h = colour_on<Space>(g, b, k);
  int rounds = 0;
  EXPECT_EQ(h.colour, reference_colours(k, rounds));
  EXPECT_EQ(h.rounds, rounds);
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
