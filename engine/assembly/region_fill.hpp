// Filling regions with a soil unit's grains at that unit's void ratio.
//
// A unit's packing recipe makes a periodic specimen (lab/lab_program.hpp);
// copies of its periodic cell laid side by side fill a region with the
// packing's own structure and void ratio, with no gas to fall: the body
// starts packed and gravity only has to load it (issue 25, item 5). Inside
// one region the copies join seamlessly (neighbouring copies are periodic
// images of each other), so the only spurious overlaps are where a region
// meets another region or the container's own periodic seam; there the
// later sphere is dropped, leaving a gap that gravity closes.
#pragma once

#include <cstdint>
#include <vector>

#include "assembly/container.hpp"
#include "model/state.hpp"

namespace soilunit::assembly {

struct PlacedSphere {
  Vec3 centre_m;
  double radius_m;
  std::uint16_t species;  ///< in the assembled model
  std::uint16_t region;
};

/// Appends to `out` the spheres of copies of `specimen`'s periodic cell laid
/// from `origin_m`: every sphere whose centre lies in `box` and which lies
/// wholly inside the container. Regions of one unit tiled from one origin
/// continue one pattern, so where they meet they join as seamlessly as the
/// copies inside a region. A sphere of specimen species k becomes species
/// species_offset + k. The specimen must be periodic along all three axes
/// (std::invalid_argument otherwise).
void tile_region(const SimState& specimen, const Vec3& origin_m, const RegionBox& box, const Container& container,
                 std::uint16_t species_offset, std::uint16_t region, std::vector<PlacedSphere>& out);

/// The origin every region's tiles are laid from: the footprint's lower
/// corner on the floor.
Vec3 tiling_origin_m(const Container& container);

/// Drops every sphere that overlaps an earlier sphere of another region, or
/// an earlier sphere across the periodic box's seam (nearest image in x and
/// y), by more than allowed_overlap_m; returns how many were dropped.
/// Deterministic: the order of `spheres` decides which of two stays. The
/// allowance is the tiles' own largest overlap (largest_overlap_m): a seam
/// contact no deeper than the packing's own contacts is one of them (a
/// periodic box a whole number of tiles wide joins its tiles seamlessly).
std::size_t drop_seam_overlaps(std::vector<PlacedSphere>& spheres, const Container& container,
                               double allowed_overlap_m);

/// The deepest overlap among a state's candidate pairs [m] (0 with none).
double largest_overlap_m(const SimState& state);

/// Expected spheres from tiling `specimen` over `box` inside the container:
/// its number density times the volume inside (for the memory check made
/// before anything is allocated).
double expected_tiled_spheres(const SimState& specimen, const RegionBox& box, const Container& container);

}  // namespace soilunit::assembly
