// Regular packings of equal spheres in a periodic cell (report Sec. 3.2.5),
// for strength checks against the closed forms of Rowe (1962) and Thornton
// (1979). Both are the densest packing (porosity 25.95%, 12 contacts), in the
// two orientations the closed forms assume; the axial direction is z.
//
//  - FCC, loaded along a cube axis [001]: square layers, each sphere resting
//    in four hollows of the layer below. Eight contacts inclined at 45 deg to
//    the load, four in the layer plane. Thornton: s1/s3 = 2(1 + mu)/(1 - mu).
//  - rhombic, loaded normal to hexagonal close-packed layers (ABC stacking,
//    layer spacing 2 sqrt(2/3) R): six contacts inclined at acos(sqrt(2/3))
//    to the load, six in the layer plane. Rowe: s1/s3 =
//    (4 + 2 sqrt2 mu)/(1 - sqrt2 mu).
// In both the in-plane contacts open once the inclined ones slide, which is
// what the closed forms assume at peak.
#pragma once

#include <array>
#include <string>

#include "core/materials.hpp"
#include "step/simulation.hpp"

namespace soilunit::lab {

enum class RegularPacking { kFccCubeAxis, kRhombic };

/// Peak principal stress ratio s1/s3 of the closed form (Eqns 3.2.5.1, 3.2.5.2).
double closed_form_stress_ratio(RegularPacking packing, double mu);

/// A periodic lattice of cells[a] repeat units along axis a, spheres exactly
/// touching, at rest, species 0. Repeat units: FCC a cube of side 2 sqrt2 R
/// (4 spheres); rhombic 2R x 2 sqrt3 R x 3 layers (6 spheres).
SimState make_regular_packing(RegularPacking packing, const Species& material, double radius_m, const std::array<int, 3>& cells);

}  // namespace soilunit::lab
