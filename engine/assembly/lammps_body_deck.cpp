#include "assembly/lammps_body_deck.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact/dialect_conversion.hpp"
#include "decks/lammps_deck.hpp"
#include "decks/periodic_triaxial_input.hpp"
#include "model/compile.hpp"

namespace soilunit::assembly {
namespace {

const auto number = decks::deck_number;

/// The body's grain species (the walls left out) as one lab config, so the
/// deck writers of the lab's decks give their pair lines.
lab::LabConfig grain_config(const Body& body) {
  const std::size_t n = body.model.species.size(), grains = n - 1;
  lab::LabConfig c;
  c.source = "assembly";
  c.law = body.model.law;
  for (std::size_t s = 0; s < grains; ++s) {
    lab::GrainClass g;
    g.material = body.model.species[s];
    g.radius_m = body.radius_of_species_m[s];
    c.specimen.grains.push_back(g);
  }
  const bool dialect = body.model.law.dialect != Dialect::kLsDyna;
  for (std::size_t a = 0; a < grains; ++a)
    for (std::size_t b = 0; b < grains; ++b) {
      if (dialect) c.test.dialect_pairs.push_back(body.model.dialect_pairs[a * n + b]);
      else c.test.pair_coefficients.push_back(body.model.pair_coefficients[a * n + b]);
    }
  return c;
}

/// "granular ..." terms of species s against the walls.
std::string wall_terms(const Body& body, std::size_t s, bool sds) {
  const std::size_t n = body.model.species.size(), w = body.wall_species;
  const double r = body.radius_of_species_m[s];
  // The wall pair as a config of two species at the grain's radius, the
  // wall's material and the grain's (soilunit's image sphere, core/walls.hpp),
  // then the dashpot of a sphere against an infinite mass: the pair's at
  // m_eff = m_w m_s / (m_w + m_s) scaled by sqrt(m_s / m_eff).
  lab::LabConfig c;
  c.source = "assembly walls";
  c.law = body.model.law;
  for (const std::size_t species : {w, s}) {
    lab::GrainClass g;
    g.material = body.model.species[species];
    g.radius_m = r;
    c.specimen.grains.push_back(g);
  }
  if (body.model.law.dialect != Dialect::kLsDyna) {
    c.test.dialect_pairs.assign(4, body.model.dialect_pairs[w * n + s]);
  } else {
    c.test.pair_coefficients.assign(4, body.model.pair_coefficients[w * n + s]);
    std::vector<contact::LammpsEquivalent> e = decks::lammps_equivalents(c, c.test, sds);
    const double m_w = c.specimen.grains[0].material.density_kg_m3, m_s = c.specimen.grains[1].material.density_kg_m3;
    e[1].pair.normal[1] *= std::sqrt((m_w + m_s) / m_w);  // equal radii: the masses go as the densities
    c.law.dialect = Dialect::kLammps;
    c.law.sub_models = e[1].sub_models;
    c.test.pair_coefficients.clear();
    c.test.dialect_pairs.assign(4, e[1].pair);
  }
  const std::string line = decks::lammps_pair_coeff_lines(c, c.test).at(1);  // the pair 1 2
  return line.substr(std::string("pair_coeff 1 2 ").size());
}

}  // namespace

decks::EngineDeck lammps_body_deck(const Body& body, const Container& container, const SettleSettings& settle) {
  if (container.shape == ContainerShape::kCylinder)
    throw std::invalid_argument("the LAMMPS deck of an assembly takes a box or a periodic box: LAMMPS's cylinder wall "
                                "has another R_eff than soilunit's (docs/physics.md section 8.3)");
  const SimState& s = body.state;
  const ParticleArrays& p = s.particles;
  const lab::LabConfig grains = grain_config(body);
  const std::vector<std::string> pair_lines = decks::lammps_pair_coeff_lines(grains, grains.test);
  const bool sds = pair_lines[0].find(" rolling sds") != std::string::npos;
  const CompiledModel compiled = compile_model(body.model, s);
  const std::size_t types = body.model.species.size() - 1;

  std::ostringstream data;
  data << "soilunit assembly, SI units\n\n" << p.size() << " atoms\n" << types << " atom types\n\n";
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    data << number(s.domain.origin_m[a]) << " " << number(s.domain.origin_m[a] + s.domain.cell_m(a, a)) << " " << axes[a]
         << "lo " << axes[a] << "hi\n";
  data << "\nAtoms # sphere\n\n";
  double froude_reference = 0;  // sum m g d
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Species& sp = body.model.species[p.species[i]];
    data << p.id[i] + 1 << " " << p.species[i] + 1 << " " << number(2 * p.radius_m[i]) << " " << number(sp.density_kg_m3)
         << " " << number(p.x[i]) << " " << number(p.y[i]) << " " << number(p.z[i]) << "\n";
    froude_reference += p.mass_kg[i] * settle.gravity_m_s2 * 2 * p.radius_m[i];
  }

  std::ostringstream in;
  const bool periodic = container.shape == ContainerShape::kPeriodicBox;
  in << "# soilunit assembly settled under gravity by soilunit's stop rule (docs/decks.md, \"Assemblies\").\n"
     << "# Runs unchanged on any number of ranks: mpirun -np K lmp -in in.settle\n"
     << "units si\natom_style sphere\natom_modify map array\nboundary " << (periodic ? "p p f" : "f f f")
     << "\ncomm_modify vel yes\nread_data body.data\npair_style granular\n";
  for (const std::string& line : pair_lines) in << line << "\n";
  in << "neighbor " << number(compiled.skin_m) << " bin\nneigh_modify delay 0 every 1 check yes\n";
  for (std::size_t t = 0; t < types; ++t) {
    const std::string terms = wall_terms(body, t, sds), id = std::to_string(t + 1);
    in << "group type" << id << " type " << id << "\n"
       << "fix floor" << id << " type" << id << " wall/gran granular " << terms << " zplane 0 NULL\n";
    if (container.shape == ContainerShape::kBox)
      in << "fix xwalls" << id << " type" << id << " wall/gran granular " << terms << " xplane "
         << number(-container.size_x_m / 2) << " " << number(container.size_x_m / 2) << "\n"
         << "fix ywalls" << id << " type" << id << " wall/gran granular " << terms << " yplane "
         << number(-container.size_y_m / 2) << " " << number(container.size_y_m / 2) << "\n";
  }
  // Whole checks within max_steps (at least one); LAMMPS's loop counter is an int.
  const std::uint64_t chunks = std::max<std::uint64_t>(1, settle.max_steps / settle.check_every_steps);
  if (chunks > 2'000'000'000ULL)
    throw std::invalid_argument("settle.max_steps / settle.check_every_steps = " + std::to_string(chunks) +
                                " checks is beyond LAMMPS's loop counter (2e9)");
  in << "fix gravity all gravity " << number(settle.gravity_m_s2) << " vector 0 0 -1\n"
     << "fix move all nve/sphere\ntimestep " << number(compiled.dt_s) << "\n"
     << "# The stop rule (lab/deposition.hpp): unbalanced-force ratio and squared grain Froude number,\n"
     << "# checked once the grains have moved. The mean contact force is the pairs' normal force.\n"
     << "compute ke all ke\nvariable fnet atom sqrt(fx*fx+fy*fy+fz*fz)\ncompute fnet all reduce ave v_fnet\n"
     << "compute contact all pair/local force cutoff radius\ncompute fc all reduce ave c_contact\n"
     << "variable froude2 equal 2*c_ke/" << number(froude_reference) << "\n"
     << "variable ufr equal c_fnet/(c_fc+1e-300)\n"
     << "thermo_style custom step atoms ke v_froude2 v_ufr\nthermo " << settle.check_every_steps << "\n"
     << "thermo_modify norm no\nvariable moved string 0\nvariable converged string 0\n"
     << "variable chunk loop " << chunks << "\nlabel settle\nrun " << settle.check_every_steps << "\n"
     << "if \"${froude2} > " << number(10 * settle.kinetic_energy_tolerance) << "\" then \"variable moved string 1\"\n"
     << "if \"${moved} == 1 && ${ufr} <= " << number(settle.unbalanced_force_tolerance) << " && ${froude2} <= "
     << number(settle.kinetic_energy_tolerance) << "\" then \"variable converged string 1\" \"jump SELF settled\"\n"
     << "next chunk\njump SELF settle\nlabel settled\n"
     << "print \"$(step) ${ufr} ${froude2} ${converged}\" file settle.txt screen no\n"
     << "compute stress all stress/atom NULL pair\n"
     << "dump final all custom 1 body.dump id type radius mass x y z vx vy vz c_stress[1] c_stress[2] c_stress[3] "
        "c_stress[4] c_stress[5] c_stress[6]\n"
     << "dump_modify final sort id format float %.17g\nrun 0\n";

  decks::EngineDeck deck;
  deck.engine = "lammps";
  deck.files.push_back({"body.data", data.str()});
  deck.files.push_back({"in.settle", in.str()});
  return deck;
}

}  // namespace soilunit::assembly
