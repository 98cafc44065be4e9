#pragma once
// Contact detection (DESIGN.md §1, contact dynamics step 2): from the cell bins, every grain
// pair whose gap is below the alert distance (tested on squared distances, see
// GrainGeometry::pair_in_contact), and every grain–wall contact of the box [0,W]×[0,H] with a
// gap below it, with what the contact projection needs.
//
// Contact record c, for c in [0, count) (the Views may be longer: their tail is unspecified):
//   first(c)    grain i;
//   second(c)   grain j > i, or a wall coded as wall_code(w) < 0;
//   key(c)      contact_key(i, second): the same contact has the same key in every step while
//               grain indices stay (warm starts match on it). Contacts are stored in increasing
//               key: by i, then by j, then i's wall contacts in wall order (left, right, bottom,
//               top);
//   normal(c)   unit normal pointing from the second member to the first (from j to i, or from
//               the wall into the box): an impulse λ ≥ 0 pushes i by +λn and j by −λn;
//   gap_m(c)    |x_i − x_j| − (d_i + d_j)/2, or the distance to the wall − d_i/2 (negative =
//               overlap);
//   inv_mass_sum_per_kg(c)  w = 1/m_i + 1/m_j (1/m_i for a wall).
// Two CSR views by grain:
//   owned_offset(i) .. owned_offset(i+1)  the contacts with first == i (a contiguous key range);
//   incident_offset(g) .. incident_offset(g+1) indexes `incident`, every contact grain g takes
//   part in, in increasing contact index, coded c where g is first and −1−c where g is second
//   (incident_contact, incident_sign): a grain gathers its impulses in a fixed order and knows
//   their sign. A pair is listed under both grains, a wall contact under its grain.
//
// Precondition: cells of at least d_max + alert distance on each side (CellGrid::for_box(W, H,
// d_max + alert)); then every pair with gap < alert lies in the 3×3 block of cells around
// either grain. Two grains at the same point get the normal (0, 1).
//
// Deterministic: count per grain → scan → fill. Every grain visits its 3×3 block in a fixed
// order (rows, then columns, then grains by index) and sorts its own short lists, so every
// View is unique, whatever the thread count. No atomics. The counting pass keeps each grain's
// first neighbours in contact (DetectionWorkspace), so that the filling passes search the block
// again only for a grain with more of them than it keeps.

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <string>

#include "kernels/bucket_sort.hpp"
#include "kernels/cell_binning.hpp"
#include "kernels/grains.hpp"
#include "kernels/kokkos_compat.hpp"
#include "kernels/types/precision.hpp"

namespace grt {

/// The walls of the box [0,W]×[0,H], in key order.
enum class Wall : int { left = 0, right = 1, bottom = 2, top = 3 };
inline constexpr int wall_count = 4;

/// A contact's second member is a grain index ≥ 0 or a wall coded in [−4, −1].
KOKKOS_INLINE_FUNCTION constexpr int wall_code(int wall) {
  return wall - wall_count;
}
KOKKOS_INLINE_FUNCTION constexpr bool is_wall(int second) {
  return second < 0;
}
KOKKOS_INLINE_FUNCTION constexpr int wall_of(int second) {
  return second + wall_count;
}

/// first in the high 32 bits, second as an unsigned 32-bit number in the low ones: a grain's
/// pair contacts by increasing j, then its wall contacts (codes 2^32 − 4 .. 2^32 − 1).
KOKKOS_INLINE_FUNCTION constexpr std::int64_t contact_key(int first, int second) {
  return std::int64_t(std::uint64_t(std::uint32_t(first)) << 32 | std::uint64_t(std::uint32_t(second)));
}
/// The members contact_key(first, second) encodes.
KOKKOS_INLINE_FUNCTION constexpr int key_first(std::int64_t key) {
  return int(std::uint64_t(key) >> 32);
}
KOKKOS_INLINE_FUNCTION constexpr int key_second(std::int64_t key) {
  return int(std::int32_t(std::uint32_t(std::uint64_t(key))));
}

/// Entries of `incident`: which contact, and the sign of its impulse on the listing grain.
KOKKOS_INLINE_FUNCTION constexpr int incident_contact(int code) {
  return code >= 0 ? code : -1 - code;
}
KOKKOS_INLINE_FUNCTION constexpr double incident_sign(int code) {
  return code >= 0 ? 1.0 : -1.0;
}

/// Index of `key` in the increasing keys(begin .. end), or −1.
template <class Keys>
KOKKOS_INLINE_FUNCTION int find_key(const Keys& keys, int begin, int end, std::int64_t key) {
  int lo = begin, hi = end;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (keys(mid) < key)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < end && keys(lo) == key ? lo : -1;
}

struct DetectionSettings {
  double width_m = 0.0;           ///< W of the box [0,W]×[0,H]
  double height_m = 0.0;          ///< H
  double alert_distance_m = 0.0;  ///< a pair or wall contact exists while its gap is below this
};

struct ContactGeometry {
  double normal_x, normal_y, gap_m;
};

/// Gaps and normals from grain positions and diameters.
template <class MemorySpace>
struct GrainGeometry {
  typename Grains<MemorySpace>::Vector position_m;
  typename Grains<MemorySpace>::Scalar diameter_m;
  double width_m, height_m, alert_m;

  /// Whether grains a and b are in contact, gap < alert, tested without a square root as
  /// |x_a − x_b|² < ((d_a + d_b)/2 + alert)², the same way round whatever the order of a, b.
  KOKKOS_INLINE_FUNCTION bool pair_in_contact(int a, int b) const {
    const int i = min_of(a, b), j = max_of(a, b);
    const double dx = double(position_m(i, 0)) - double(position_m(j, 0));
    const double dy = double(position_m(i, 1)) - double(position_m(j, 1));
    const double reach = 0.5 * (double(diameter_m(i)) + double(diameter_m(j))) + alert_m;
    return dx * dx + dy * dy < reach * reach;
  }
  KOKKOS_INLINE_FUNCTION bool wall_in_contact(int i, int w) const { return wall(i, w).gap_m < alert_m; }

  /// Pair (i, j), normal from j to i.
  KOKKOS_INLINE_FUNCTION ContactGeometry pair(int i, int j) const {
    const double dx = double(position_m(i, 0)) - double(position_m(j, 0));
    const double dy = double(position_m(i, 1)) - double(position_m(j, 1));
    const double distance = math::sqrt(dx * dx + dy * dy);
    const double gap = distance - 0.5 * (double(diameter_m(i)) + double(diameter_m(j)));
    if (distance > 0.0) return {dx / distance, dy / distance, gap};
    return {0.0, 1.0, gap};
  }

  KOKKOS_INLINE_FUNCTION ContactGeometry wall(int i, int w) const {
    const double x = position_m(i, 0), y = position_m(i, 1), r = 0.5 * double(diameter_m(i));
    if (w == int(Wall::left)) return {1.0, 0.0, x - r};
    if (w == int(Wall::right)) return {-1.0, 0.0, width_m - x - r};
    if (w == int(Wall::bottom)) return {0.0, 1.0, y - r};
    return {0.0, -1.0, height_m - y - r};
  }
};

/// Calls visit(j) for every grain j ≠ i in the 3×3 block of cells around i's cell: rows, then
/// columns, in increasing order, and the grains of a cell in increasing index. The cells of one
/// row of the block are adjacent in the bins, so each row is one contiguous range.
template <class MemorySpace, class Visit>
KOKKOS_INLINE_FUNCTION void for_each_neighbour(const CellBins<MemorySpace>& bins, int i, Visit&& visit) {
  const int nx = bins.grid.nx, ny = bins.grid.ny;
  const int cell = bins.cell_of_grain(i);
  const int cx = cell % nx, cy = cell / nx;
  const int x_first = max_of(cx - 1, 0), x_last = min_of(cx + 1, nx - 1);
  for (int y = max_of(cy - 1, 0); y <= min_of(cy + 1, ny - 1); ++y)
    for (int k = bins.offset(y * nx + x_first); k < bins.offset(y * nx + x_last + 1); ++k) {
      const int j = bins.sorted_grain(k);
      if (j != i) visit(j);
    }
}

template <class MemorySpace>
struct Contacts {
  using IndexView = Kokkos::View<int*, MemorySpace>;
  using KeyView = Kokkos::View<std::int64_t*, MemorySpace>;
  using Vector = Kokkos::View<Real* [2], MemorySpace>;
  using Scalar = Kokkos::View<Real*, MemorySpace>;

  int count = 0;           ///< contacts
  int incident_count = 0;  ///< entries of `incident`: two per pair, one per wall contact
  IndexView first, second;
  KeyView key;
  Vector normal;
  Scalar gap_m;
  Scalar inv_mass_sum_per_kg;
  IndexView owned_offset;     ///< [N + 1]
  IndexView incident_offset;  ///< [N + 1]
  IndexView incident;
};

namespace detail {

/// Grows `view` to at least n entries (an eighth more, so a slowly growing contact count does
/// not reallocate every step); its content is not kept.
template <class View>
void reserve_entries(View& view, int n, const std::string& label) {
  if (int(view.extent(0)) < n) view = View(Kokkos::view_alloc(label, Kokkos::WithoutInitializing), n + n / 8);
}

}  // namespace detail

/// Copies into `values` (grown to the contact count if needed) the entry of `previous_values`
/// for every contact of `contacts` found by key in `previous`, and `absent` for the others:
/// what a solve keeps from step to step (impulses, colours) follows its contact. With the same
/// grains as before, a key is looked for among its first grain's previous contacts only;
/// otherwise (a list restored from a file has no per-grain offsets) in the whole previous list.
template <class ExecSpace, class Values>
void carry_over_by_key(const Contacts<typename ExecSpace::memory_space>& previous, const Values& previous_values,
                       const Contacts<typename ExecSpace::memory_space>& contacts, Values& values,
                       typename Values::non_const_value_type absent, const std::string& label) {
  detail::reserve_entries(values, contacts.count, label);
  auto old_key = previous.key;
  auto old_owned = previous.owned_offset;
  auto key = contacts.key;
  auto first = contacts.first;
  auto out = values;
  const int old_count = previous.count;
  const bool same_grains = previous.owned_offset.extent(0) == contacts.owned_offset.extent(0);
  Kokkos::parallel_for(
      "grt::carry_over_by_key", Kokkos::RangePolicy<ExecSpace>(0, contacts.count), KOKKOS_LAMBDA(const int c) {
        const int i = first(c);
        const int found = same_grains ? find_key(old_key, old_owned(i), old_owned(i + 1), key(c))
                                      : find_key(old_key, 0, old_count, key(c));
        out(c) = found >= 0 ? previous_values(found) : absent;
      });
}

/// What detect_contacts' counting pass leaves for its filling passes, kept between calls so that
/// its storage is reused: each grain's neighbours in contact above it (j > i) and below it
/// (j < i), in the order of the search, up to `capacity` of each; their counts may exceed it.
template <class MemorySpace>
struct DetectionWorkspace {
  static constexpr int capacity = 8;               ///< a grain in a dense 2D packing has about six neighbours
  Kokkos::View<int**, MemorySpace> above, below;   ///< [N][capacity]
  Kokkos::View<int* [2], MemorySpace> near_count;  ///< (above, below) per grain
};

namespace detail {

/// Calls visit(j) for every grain j > i (`above`) or j < i in contact with i: from the workspace
/// if the counting pass kept them all, else by searching the block again, in the same order.
template <class Mem, class Visit>
KOKKOS_INLINE_FUNCTION void for_each_near_grain(const GrainGeometry<Mem>& geometry, const CellBins<Mem>& bins,
                                                const DetectionWorkspace<Mem>& workspace, int i, bool above,
                                                Visit&& visit) {
  const int count = workspace.near_count(i, above ? 0 : 1);
  if (count <= DetectionWorkspace<Mem>::capacity) {
    for (int m = 0; m < count; ++m) visit(above ? workspace.above(i, m) : workspace.below(i, m));
    return;
  }
  for_each_neighbour(bins, i, [&](const int j) {
    if ((j > i) == above && geometry.pair_in_contact(i, j)) visit(j);
  });
}

template <class ExecSpace, class Mem>
void count_contacts(const GrainGeometry<Mem>& geometry, const CellBins<Mem>& bins, const Contacts<Mem>& contacts,
                    const DetectionWorkspace<Mem>& workspace, int n) {
  constexpr int capacity = DetectionWorkspace<Mem>::capacity;
  auto owned_offset = contacts.owned_offset;
  auto incident_offset = contacts.incident_offset;
  auto w = workspace;
  Kokkos::parallel_for(
      "grt::detect_contacts::count", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
        int above = 0, below = 0, walls = 0;
        for_each_neighbour(bins, i, [&](const int j) {
          if (!geometry.pair_in_contact(i, j)) return;
          if (j > i) {
            if (above < capacity) w.above(i, above) = j;
            ++above;
          } else {
            if (below < capacity) w.below(i, below) = j;
            ++below;
          }
        });
        for (int wall = 0; wall < wall_count; ++wall)
          if (geometry.wall_in_contact(i, wall)) ++walls;
        w.near_count(i, 0) = above;
        w.near_count(i, 1) = below;
        owned_offset(i + 1) = above + walls;
        incident_offset(i + 1) = above + below + walls;
      });
}

template <class ExecSpace, class Mem>
void fill_owned_contacts(const GrainGeometry<Mem>& geometry, const CellBins<Mem>& bins,
                         const typename Grains<Mem>::Scalar& inv_mass, const Contacts<Mem>& contacts,
                         const DetectionWorkspace<Mem>& workspace, int n) {
  auto k = contacts;
  auto w = workspace;
  Kokkos::parallel_for(
      "grt::detect_contacts::fill", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
        const int begin = k.owned_offset(i);
        int c = begin;
        for_each_near_grain(geometry, bins, w, i, true, [&](const int j) { k.second(c++) = j; });
        insertion_sort(k.second, begin, c, [](const int j) { return j; });
        for (int w = 0; w < wall_count; ++w)
          if (geometry.wall_in_contact(i, w)) k.second(c++) = wall_code(w);
        for (c = begin; c < k.owned_offset(i + 1); ++c) {
          const int s = k.second(c);
          const ContactGeometry g = is_wall(s) ? geometry.wall(i, wall_of(s)) : geometry.pair(i, s);
          k.first(c) = i;
          k.key(c) = contact_key(i, s);
          k.normal(c, 0) = Real(g.normal_x);
          k.normal(c, 1) = Real(g.normal_y);
          k.gap_m(c) = Real(g.gap_m);
          k.inv_mass_sum_per_kg(c) = inv_mass(i) + (is_wall(s) ? Real(0) : inv_mass(s));
        }
      });
}

/// Grain g lists the contacts (j, g), j < g, found in j's owned range by key and sorted by
/// index (= by j), then its own contacts, which come later in key order.
template <class ExecSpace, class Mem>
void fill_incidence(const GrainGeometry<Mem>& geometry, const CellBins<Mem>& bins, const Contacts<Mem>& contacts,
                    const DetectionWorkspace<Mem>& workspace, int n) {
  auto k = contacts;
  auto w = workspace;
  Kokkos::parallel_for(
      "grt::detect_contacts::incidence", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int g) {
        const int begin = k.incident_offset(g);
        int p = begin;
        for_each_near_grain(geometry, bins, w, g, false, [&](const int j) {
          k.incident(p++) = -1 - find_key(k.key, k.owned_offset(j), k.owned_offset(j + 1), contact_key(j, g));
        });
        insertion_sort(k.incident, begin, p, [](const int code) { return incident_contact(code); });
        for (int c = k.owned_offset(g); c < k.owned_offset(g + 1); ++c) k.incident(p++) = c;
      });
}

}  // namespace detail

/// Detects the contacts of `grains` binned in `bins` (see the precondition above) into
/// `contacts`, reusing its Views and those of `workspace` where they are large enough.
template <class ExecSpace>
void detect_contacts(const Grains<typename ExecSpace::memory_space>& grains,
                     const CellBins<typename ExecSpace::memory_space>& bins, const DetectionSettings& settings,
                     Contacts<typename ExecSpace::memory_space>& contacts,
                     DetectionWorkspace<typename ExecSpace::memory_space>& workspace) {
  using Mem = typename ExecSpace::memory_space;
  const int n = int(grains.size());
  const GrainGeometry<Mem> geometry{grains.position_m, grains.diameter_m, settings.width_m, settings.height_m,
                                    settings.alert_distance_m};
  // Entry 0 of the offsets is 0 from allocation on and never written.
  if (int(contacts.owned_offset.extent(0)) != n + 1) {
    contacts.owned_offset = typename Contacts<Mem>::IndexView("contact_owned_offset", n + 1);
    contacts.incident_offset = typename Contacts<Mem>::IndexView("contact_incident_offset", n + 1);
  }
  if (int(workspace.near_count.extent(0)) != n) {
    constexpr int capacity = DetectionWorkspace<Mem>::capacity;
    workspace.above =
        Kokkos::View<int**, Mem>(Kokkos::view_alloc("detection_above", Kokkos::WithoutInitializing), n, capacity);
    workspace.below =
        Kokkos::View<int**, Mem>(Kokkos::view_alloc("detection_below", Kokkos::WithoutInitializing), n, capacity);
    workspace.near_count =
        Kokkos::View<int* [2], Mem>(Kokkos::view_alloc("detection_near_count", Kokkos::WithoutInitializing), n);
  }
  detail::count_contacts<ExecSpace>(geometry, bins, contacts, workspace, n);
  contacts.count = counts_to_offsets<ExecSpace>(contacts.owned_offset);
  contacts.incident_count = counts_to_offsets<ExecSpace>(contacts.incident_offset);

  detail::reserve_entries(contacts.first, contacts.count, "contact_first");
  detail::reserve_entries(contacts.second, contacts.count, "contact_second");
  detail::reserve_entries(contacts.key, contacts.count, "contact_key");
  detail::reserve_entries(contacts.normal, contacts.count, "contact_normal");
  detail::reserve_entries(contacts.gap_m, contacts.count, "contact_gap");
  detail::reserve_entries(contacts.inv_mass_sum_per_kg, contacts.count, "contact_inv_mass_sum");
  detail::reserve_entries(contacts.incident, contacts.incident_count, "contact_incident");
  detail::fill_owned_contacts<ExecSpace>(geometry, bins, grains.inv_mass_per_kg, contacts, workspace, n);
  detail::fill_incidence<ExecSpace>(geometry, bins, contacts, workspace, n);
}

/// detect_contacts with a workspace of its own.
template <class ExecSpace>
void detect_contacts(const Grains<typename ExecSpace::memory_space>& grains,
                     const CellBins<typename ExecSpace::memory_space>& bins, const DetectionSettings& settings,
                     Contacts<typename ExecSpace::memory_space>& contacts) {
  DetectionWorkspace<typename ExecSpace::memory_space> workspace;
  detect_contacts<ExecSpace>(grains, bins, settings, contacts, workspace);
}

}  // namespace grt
