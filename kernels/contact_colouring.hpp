#pragma once
// Contact colouring for the coloured Gauss–Seidel sweeps: colours such that no two contacts of
// one colour share a grain (a wall contact touches only its grain), so the contacts of a colour
// can be updated in parallel, each writing its own grains' velocities.
//
// The algorithm colours in rounds with random proposals and deterministic conflict resolution
// (after Luby and Johansson). A contact's neighbours are the contacts sharing a grain with it;
// with a neighbours, its palette is the colours 0 .. a, of which its coloured neighbours take at
// most a. A round has two passes over the uncoloured contacts:
//   1. each proposes one of its free palette colours, picked by hash(hash(key) + round) modulo
//      their number (hash = splitmix64);
//   2. each keeps its proposal unless an uncoloured neighbour with a higher priority (hash(key),
//      index) proposed the same colour; the others try again in the next round.
// Pass 1 reads only the colours of the rounds before, pass 2 only those and the proposals, and
// each writes its own View, so the result does not depend on thread count or timing: it is the
// unique colouring of these rules. The highest-priority uncoloured contact always keeps its
// proposal, and as proposals spread over the palette, most do: the rounds are few, unlike
// greedy smallest-colour rounds, where all proposals collide on the small colours. At the end
// the colours that occur are numbered consecutively, in order; there are at most (largest
// number of neighbours of a contact) + 1.
//
// From step to step most contacts persist: colour_contacts takes the last step's colours,
// carried over by contact key, as the start and colours only the contacts that are new, in the
// same rounds (the rounds were most of a step's cost on 1e5 grains when every step started
// from nothing).
//
// Output: colour(c) for c in [0, count); colour_offset(k) .. colour_offset(k+1) indexes
// colour_contact, the contacts of colour k by increasing index (a counting sort over fixed
// chunks of contacts, list_by_colour), with a host copy of the offsets for launching one kernel
// per colour.

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kernels/contact_detection.hpp"

namespace grt {

template <class MemorySpace>
struct ContactColouring {
  using IndexView = Kokkos::View<int*, MemorySpace>;
  int colour_count = 0;
  int rounds = 0;  ///< rounds used
  IndexView colour;
  IndexView colour_offset;  ///< [colour_count + 1]
  IndexView colour_contact;
  typename IndexView::HostMirror colour_offset_host;
  IndexView proposal, next_colour;  ///< the scratch Views of the rounds
  IndexView chunk_cursor;           ///< the scratch View of the listing by colour
  IndexView palette_offset;         ///< [palette colours + 1], the listing's offsets before renumbering
  typename IndexView::HostMirror palette_offset_host;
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

/// Whether contact d has the higher priority, (hash(key), index), of d and c.
template <class MemorySpace>
KOKKOS_INLINE_FUNCTION bool outranks(const Contacts<MemorySpace>& contacts, int d, int c) {
  const std::uint64_t theirs = colouring_hash(contacts.key(d)), mine = colouring_hash(contacts.key(c));
  return theirs > mine || (theirs == mine && d > c);
}

KOKKOS_INLINE_FUNCTION int count_bits(std::uint64_t bits) {
  int n = 0;
  for (; bits != 0; bits &= bits - 1) ++n;
  return n;
}

/// Contacts sharing a grain with c.
template <class MemorySpace>
KOKKOS_INLINE_FUNCTION int adjacent_count(const Contacts<MemorySpace>& contacts, int c) {
  const auto& offset = contacts.incident_offset;
  const int i = contacts.first(c), j = contacts.second(c);
  return offset(i + 1) - offset(i) - 1 + (is_wall(j) ? 0 : offset(j + 1) - offset(j) - 1);
}

/// The free colours of c's palette in [base, base + 64), as bits.
template <class MemorySpace, class Colours>
KOKKOS_INLINE_FUNCTION std::uint64_t free_palette_bits(const Contacts<MemorySpace>& contacts, const Colours& colour,
                                                       int c, int palette, int base) {
  const int width = min_of(64, palette - base);
  std::uint64_t free = width == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << width) - 1;
  for_each_adjacent_contact(contacts, c, [&](const int d) {
    const int k = colour(d) - base;
    if (k >= 0 && k < width) free &= ~(std::uint64_t(1) << k);
  });
  return free;
}

/// The free palette colour of c number `pick` modulo their number, counted from colour 0.
template <class MemorySpace, class Colours>
KOKKOS_INLINE_FUNCTION int pick_free_colour(const Contacts<MemorySpace>& contacts, const Colours& colour, int c,
                                            std::uint64_t pick) {
  const int palette = adjacent_count(contacts, c) + 1;
  const std::uint64_t first_window = free_palette_bits(contacts, colour, c, palette, 0);  // usually all of it
  int free_count = count_bits(first_window);
  for (int base = 64; base < palette; base += 64)
    free_count += count_bits(free_palette_bits(contacts, colour, c, palette, base));
  int k = int(pick % std::uint64_t(free_count));
  for (int base = 0;; base += 64) {
    std::uint64_t free = base == 0 ? first_window : free_palette_bits(contacts, colour, c, palette, base);
    const int here = count_bits(free);
    if (k < here) {
      for (; k > 0; --k) free &= free - 1;  // drop the k lowest free colours
      int bit = 0;
      while (((free >> bit) & 1u) == 0) ++bit;
      return base + bit;
    }
    k -= here;
  }
}

/// One round from `colour` into `next` (see above); returns the contacts still uncoloured.
template <class ExecSpace, class Mem>
int colouring_round(const Contacts<Mem>& contacts, int round, const Kokkos::View<int*, Mem>& colour,
                    const Kokkos::View<int*, Mem>& proposal, const Kokkos::View<int*, Mem>& next) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  Kokkos::parallel_for(
      "grt::colour_contacts::propose", Policy(0, contacts.count), KOKKOS_LAMBDA(const int c) {
        if (colour(c) >= 0) return;
        const std::uint64_t pick = colouring_hash(std::int64_t(colouring_hash(contacts.key(c)) + std::uint64_t(round)));
        proposal(c) = pick_free_colour(contacts, colour, c, pick);
      });
  int uncoloured = 0;
  Kokkos::parallel_reduce(
      "grt::colour_contacts::resolve", Policy(0, contacts.count),
      KOKKOS_LAMBDA(const int c, int& left) {
        if (colour(c) >= 0) {
          next(c) = colour(c);
          return;
        }
        bool keeps = true;
        for_each_adjacent_contact(contacts, c, [&](const int d) {
          if (colour(d) < 0 && proposal(d) == proposal(c) && outranks(contacts, d, c)) keeps = false;
        });
        next(c) = keeps ? proposal(c) : -1;
        if (!keeps) ++left;
      },
      uncoloured);
  return uncoloured;
}

/// Copies `start` into `colour`, except where an adjacent contact of higher priority has the
/// same start colour (−1 there); returns the contacts left uncoloured.
template <class ExecSpace, class Mem>
int keep_start_colours(const Contacts<Mem>& contacts, const Kokkos::View<int*, Mem>& start,
                       const Kokkos::View<int*, Mem>& colour) {
  int uncoloured = 0;
  Kokkos::parallel_reduce(
      "grt::colour_contacts::keep_start", Kokkos::RangePolicy<ExecSpace>(0, contacts.count),
      KOKKOS_LAMBDA(const int c, int& left) {
        bool keeps = start(c) >= 0;
        if (keeps)
          for_each_adjacent_contact(contacts, c, [&](const int d) {
            if (start(d) == start(c) && outranks(contacts, d, c)) keeps = false;
          });
        colour(c) = keeps ? start(c) : -1;
        if (!keeps) ++left;
      },
      uncoloured);
  return uncoloured;
}

/// Drops the unused colours of the palette from the listing (palette_offset_host) into
/// colour_offset, and renumbers the contacts' colours to match.
template <class ExecSpace, class Mem>
void number_used_colours(ContactColouring<Mem>& colouring, int count, int palette_colours) {
  const auto& palette_offset = colouring.palette_offset_host;
  Kokkos::View<int*, Mem> renumbered("colour_renumbered", palette_colours);
  auto renumbered_host = Kokkos::create_mirror_view(renumbered);
  std::vector<int> offset{0};
  for (int k = 0; k < palette_colours; ++k) {
    renumbered_host(k) = int(offset.size()) - 1;
    if (palette_offset(k + 1) > palette_offset(k)) offset.push_back(palette_offset(k + 1));
  }
  const int used = int(offset.size()) - 1;
  colouring.colour_count = used;
  if (int(colouring.colour_offset.extent(0)) != used + 1) {
    colouring.colour_offset = Kokkos::View<int*, Mem>("contact_colour_offset", used + 1);
    colouring.colour_offset_host = Kokkos::create_mirror_view(colouring.colour_offset);
  }
  for (int k = 0; k <= used; ++k) colouring.colour_offset_host(k) = offset[k];
  Kokkos::deep_copy(colouring.colour_offset, colouring.colour_offset_host);
  if (used == palette_colours) return;
  Kokkos::deep_copy(renumbered, renumbered_host);
  auto colour = colouring.colour;
  Kokkos::parallel_for(
      "grt::colour_contacts::renumber", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(const int c) { colour(c) = renumbered(colour(c)); });
}

/// Contacts per chunk of the listing by colour: a fixed number, so that the listing does not
/// depend on the thread count, and small, so that a GPU has a thread per chunk to spare.
inline constexpr int listing_chunk = 256;

/// Lists the contacts of each colour by increasing index, as a counting sort over fixed chunks
/// of contacts: each chunk counts its contacts of each colour, one scan over (colour, chunk) in
/// that order makes the counts the chunks' first positions, and each chunk writes its contacts
/// there in order. Three launches, whatever the number of colours. The colours that occur are
/// then numbered consecutively, in their order: a colour of the palette may stay unused.
template <class ExecSpace, class Mem>
void list_by_colour(ContactColouring<Mem>& colouring, int count, int palette_colours) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  const int chunks = (count + listing_chunk - 1) / listing_chunk;
  reserve_entries(colouring.chunk_cursor, chunks * palette_colours, "contact_colour_chunk_cursor");
  if (int(colouring.palette_offset.extent(0)) < palette_colours + 1) {
    colouring.palette_offset = Kokkos::View<int*, Mem>("contact_palette_offset", palette_colours + 1);
    colouring.palette_offset_host = Kokkos::create_mirror_view(colouring.palette_offset);
  }
  auto colour = colouring.colour;
  auto by_colour = colouring.colour_contact;
  auto cursor = colouring.chunk_cursor;  // entry colour · chunks + chunk
  auto palette_offset = colouring.palette_offset;
  Kokkos::parallel_for(
      "grt::colour_contacts::count_chunks", Policy(0, chunks), KOKKOS_LAMBDA(const int chunk) {
        for (int k = 0; k < palette_colours; ++k) cursor(k * chunks + chunk) = 0;
        for (int c = chunk * listing_chunk; c < min_of(count, (chunk + 1) * listing_chunk); ++c)
          ++cursor(colour(c) * chunks + chunk);
      });
  Kokkos::parallel_scan(
      "grt::colour_contacts::chunk_offsets", Policy(0, chunks * palette_colours),
      KOKKOS_LAMBDA(const int q, int& partial, const bool final) {
        const int here = cursor(q);
        if (final) {
          cursor(q) = partial;
          if (q % chunks == 0) palette_offset(q / chunks) = partial;
        }
        partial += here;
      });
  Kokkos::parallel_for(
      "grt::colour_contacts::list", Policy(0, chunks), KOKKOS_LAMBDA(const int chunk) {
        for (int c = chunk * listing_chunk; c < min_of(count, (chunk + 1) * listing_chunk); ++c)
          by_colour(cursor(colour(c) * chunks + chunk)++) = c;
      });
  Kokkos::deep_copy(colouring.palette_offset_host, colouring.palette_offset);
  colouring.palette_offset_host(palette_colours) = count;
  number_used_colours<ExecSpace>(colouring, count, palette_colours);
}

}  // namespace detail

/// The colours 0 .. colours−1 in the order of hash(hash(seed) + colour): a permutation that a
/// seed fixes, and that looks random from seed to seed.
inline std::vector<int> shuffled_colours(int colours, std::int64_t seed) {
  std::vector<std::pair<std::uint64_t, int>> keyed(colours);
  const std::uint64_t base = colouring_hash(seed);
  for (int k = 0; k < colours; ++k) keyed[k] = {colouring_hash(std::int64_t(base + std::uint64_t(k))), k};
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(colours);
  for (int k = 0; k < colours; ++k) order[k] = keyed[k].second;
  return order;
}

/// Colours `contacts` (see above) into `colouring`, reusing its Views where large enough.
/// `start`: a colour ≥ 0 to keep, or −1, per contact (the last step's colours carried over by
/// key, carry_over_by_key: when a contact graph changes a little from step to step, the rounds
/// then colour only the new contacts), or empty to colour every contact. Start colours are a
/// valid partial colouring when carried from a valid one (two contacts that both persist share
/// the same grain as before, or none); where they are not (a tampered checkpoint), the rule of
/// the rounds applies to them too: of two adjacent contacts with the same start colour, only the
/// one of higher priority keeps it. The result depends only on the contacts and `start`.
template <class ExecSpace>
void colour_contacts(const Contacts<typename ExecSpace::memory_space>& contacts,
                     ContactColouring<typename ExecSpace::memory_space>& colouring,
                     const typename ContactColouring<typename ExecSpace::memory_space>::IndexView& start = {}) {
  const int count = contacts.count;
  detail::reserve_entries(colouring.colour, count, "contact_colour");
  detail::reserve_entries(colouring.proposal, count, "contact_colour_proposal");
  detail::reserve_entries(colouring.next_colour, count, "contact_next_colour");
  detail::reserve_entries(colouring.colour_contact, count, "contact_by_colour");
  int left = count;
  if (start.extent(0) == 0)
    Kokkos::deep_copy(colouring.colour, -1);
  else
    left = detail::keep_start_colours<ExecSpace>(contacts, start, colouring.colour);
  for (colouring.rounds = 0; left > 0; ++colouring.rounds) {
    left = detail::colouring_round<ExecSpace>(contacts, colouring.rounds, colouring.colour, colouring.proposal,
                                              colouring.next_colour);
    std::swap(colouring.colour, colouring.next_colour);
  }
  int largest = -1;
  auto colour = colouring.colour;
  Kokkos::parallel_reduce(
      "grt::colour_contacts::count", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(const int c, int& m) { m = max_of(m, colour(c)); }, Kokkos::Max<int>(largest));
  detail::list_by_colour<ExecSpace>(colouring, count, count > 0 ? largest + 1 : 0);
}

}  // namespace grt
