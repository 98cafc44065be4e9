#pragma once
// Contact colouring for the coloured Gauss–Seidel sweeps: colours such that no two contacts of
// one colour share a grain (a wall contact touches only its grain), so the contacts of a colour
// can be updated in parallel, each writing its own grains' velocities.
//
// The algorithm is Jones–Plassmann greedy colouring with deterministic priorities. Each contact
// has the priority (hash(key), index), hash = splitmix64, which is pseudo-random, so the rounds
// below stay few (O(log contacts) in practice). In every round, each uncoloured contact whose
// priority beats that of every uncoloured contact sharing a grain with it takes the smallest
// colour that none of its coloured neighbours has. A round reads the colours of the round before
// and writes a second View, so the result does not depend on thread count or timing: it is the
// unique colouring of these rules. It uses at most (largest number of contacts sharing a grain
// with one contact) + 1 colours.
//
// Output: colour(c) for c in [0, count); colour_offset(k) .. colour_offset(k+1) indexes
// colour_contact, the contacts of colour k by increasing index (with a host copy of the offsets
// for launching one kernel per colour).

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <string>
#include <utility>

#include "kernels/bucket_sort.hpp"
#include "kernels/contact_detection.hpp"

namespace grt {

template <class MemorySpace>
struct ContactColouring {
  using IndexView = Kokkos::View<int*, MemorySpace>;
  int colour_count = 0;
  int rounds = 0;  ///< Jones–Plassmann rounds used
  IndexView colour;
  IndexView colour_offset;  ///< [colour_count + 1]
  IndexView colour_contact;
  typename IndexView::HostMirror colour_offset_host;
  IndexView next_colour;  ///< the second buffer of the rounds
};

KOKKOS_INLINE_FUNCTION std::uint64_t colouring_hash(std::int64_t key) {
  std::uint64_t z = std::uint64_t(key) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Calls visit(d) for every contact d ≠ c that shares a grain with c.
template <class MemorySpace, class Visit>
KOKKOS_INLINE_FUNCTION void for_each_adjacent_contact(const Contacts<MemorySpace>& contacts, int c, Visit&& visit) {
  const int members[2] = {contacts.first(c), contacts.second(c)};
  for (int m = 0; m < (is_wall(members[1]) ? 1 : 2); ++m)
    for (int p = contacts.incident_offset(members[m]); p < contacts.incident_offset(members[m] + 1); ++p) {
      const int d = incident_contact(contacts.incident(p));
      if (d != c) visit(d);
    }
}

namespace detail {

/// Smallest colour ≥ 0 that no adjacent contact has in `colour`, looked for 64 colours at a time.
template <class MemorySpace, class Colours>
KOKKOS_INLINE_FUNCTION int smallest_free_colour(const Contacts<MemorySpace>& contacts, const Colours& colour, int c) {
  for (int base = 0;; base += 64) {
    std::uint64_t used = 0;
    for_each_adjacent_contact(contacts, c, [&](const int d) {
      const int k = colour(d) - base;
      if (k >= 0 && k < 64) used |= std::uint64_t(1) << k;
    });
    if (used != ~std::uint64_t(0)) {
      int k = 0;
      while ((used >> k) & 1u) ++k;
      return base + k;
    }
  }
}

/// One Jones–Plassmann round from `colour` into `next`; returns the contacts still uncoloured.
template <class ExecSpace, class Mem>
int colouring_round(const Contacts<Mem>& contacts, const Kokkos::View<int*, Mem>& colour,
                    const Kokkos::View<int*, Mem>& next) {
  int uncoloured = 0;
  Kokkos::parallel_reduce(
      "grt::colour_contacts::round", Kokkos::RangePolicy<ExecSpace>(0, contacts.count),
      KOKKOS_LAMBDA(const int c, int& left) {
        if (colour(c) >= 0) {
          next(c) = colour(c);
          return;
        }
        const std::uint64_t mine = colouring_hash(contacts.key(c));
        bool wins = true;
        for_each_adjacent_contact(contacts, c, [&](const int d) {
          if (colour(d) >= 0) return;
          const std::uint64_t theirs = colouring_hash(contacts.key(d));
          if (theirs > mine || (theirs == mine && d > c)) wins = false;
        });
        next(c) = wins ? smallest_free_colour(contacts, colour, c) : -1;
        if (!wins) ++left;
      },
      uncoloured);
  return uncoloured;
}

}  // namespace detail

/// Colours `contacts` (see above) into `colouring`, reusing its Views where large enough.
template <class ExecSpace>
void colour_contacts(const Contacts<typename ExecSpace::memory_space>& contacts,
                     ContactColouring<typename ExecSpace::memory_space>& colouring) {
  using Mem = typename ExecSpace::memory_space;
  const int count = contacts.count;
  detail::reserve_entries(colouring.colour, count, "contact_colour");
  detail::reserve_entries(colouring.next_colour, count, "contact_next_colour");
  detail::reserve_entries(colouring.colour_contact, count, "contact_by_colour");
  Kokkos::deep_copy(colouring.colour, -1);
  colouring.rounds = 0;
  for (int left = count; left > 0; ++colouring.rounds) {
    left = detail::colouring_round<ExecSpace>(contacts, colouring.colour, colouring.next_colour);
    std::swap(colouring.colour, colouring.next_colour);
  }
  int largest = -1;
  auto colour = colouring.colour;
  Kokkos::parallel_reduce(
      "grt::colour_contacts::count", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(const int c, int& m) { m = max_of(m, colour(c)); }, Kokkos::Max<int>(largest));
  colouring.colour_count = count > 0 ? largest + 1 : 0;
  if (int(colouring.colour_offset.extent(0)) != colouring.colour_count + 1)
    colouring.colour_offset = Kokkos::View<int*, Mem>("contact_colour_offset", colouring.colour_count + 1);
  bucket_sort<ExecSpace>(colouring.colour, count, colouring.colour_offset, colouring.colour_contact);
  colouring.colour_offset_host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), colouring.colour_offset);
}

}  // namespace grt
