// The soft start on the report's stiff material (Table 4.3.1.1, K 3.33e10 Pa)
// at a high friction, where each undamped stiffening sets off a slow
// rearrangement: the stiffening stages' local damping must end them about
// ten times sooner and leave the packing as it was.
#include <gtest/gtest.h>

#include <string>

#include "assembly/body.hpp"
#include "assembly/geostatic.hpp"
#include "lab/lab_program.hpp"
#include "../test_helpers.hpp"

namespace soilunit::assembly {
namespace {

using test::note;
using test::num;

TEST(StiffSettle, DampedStiffeningStagesEndSoonerWithTheSamePorosity) {
  test::use_one_thread();
  // The report_column scene's unit at mu 0.6 (what its sweep script sets),
  // in a 500-sphere tile; 2 x 2 tiles of a periodic box, 0.04 m deep: 1,960 spheres.
  lab::LabConfig unit = lab::load_lab_config(std::string(SOILUNIT_SOURCE_DIR) + "/configs/assembly/table_4_3_1_1_unit.json");
  for (lab::StageModel* stage : {&unit.packing, &unit.test})
    for (PairCoefficients& c : stage->pair_coefficients) c.mu_sliding = 0.6;
  unit.specimen.particles = 500;
  const lab::Specimen tile = lab::pack_specimen(unit).specimen;
  AssemblySpec spec;
  spec.container.shape = ContainerShape::kPeriodicBox;
  spec.container.size_x_m = 2 * tile.state.domain.cell_m(0, 0);
  spec.container.size_y_m = 2 * tile.state.domain.cell_m(1, 1);
  spec.container.height_m = 0.04;
  spec.units.push_back({"unit", unit, tile});
  spec.regions.push_back({"layer",
                          {Vec3(-spec.container.size_x_m / 2, -spec.container.size_y_m / 2, 0),
                           Vec3(spec.container.size_x_m / 2, spec.container.size_y_m / 2, 0.04)},
                          0});
  spec.settle.soft_start_stiffness = 0.01;
  spec.settle.max_steps = 3'000'000;
  struct Settled {
    Body body;
    lab::DepositionResult result;
    std::uint64_t stiffening_steps() const { return result.steps - body.soft_start_steps; }
    double porosity(const Container& c) const { return bulk_volumes(body.state, c).porosity; }
  };
  auto settle = [&](double damping) {
    AssemblySpec s = spec;
    s.settle.stiffening_local_damping = damping;
    Settled out{build_body(s), {}};
    out.result = settle_body(out.body, s.settle);
    return out;
  };
  const Settled undamped = settle(0.0), damped = settle(0.7);
  note("stiffening stages: " + std::to_string(undamped.stiffening_steps()) + " steps undamped, " +
       std::to_string(damped.stiffening_steps()) + " with 0.7, after a soft stage of " +
       std::to_string(damped.body.soft_start_steps) + "; porosity " + num(undamped.porosity(spec.container)) +
       " and " + num(damped.porosity(spec.container)));
  ASSERT_TRUE(undamped.result.converged);
  ASSERT_TRUE(damped.result.converged);
  // The damping starts after the soft stage, which is the same run to the
  // bit, and the body's own model stays undamped.
  EXPECT_EQ(damped.body.soft_start_steps, undamped.body.soft_start_steps);
  EXPECT_EQ(damped.body.model.local_damping, 0.0);
  // Measured 574,000 undamped against 57,500 damped (10x): at least 4x
  // leaves room for another compiler's rounding to send the rearrangements
  // elsewhere, and still fails if the damping no longer reaches the stages.
  EXPECT_GT(undamped.stiffening_steps(), 4 * damped.stiffening_steps());
  // The same packing: 0.005 is the LAMMPS comparison's bound on porosity
  // (measured 0.0011; the undamped stages compact the layer a little).
  EXPECT_NEAR(damped.porosity(spec.container), undamped.porosity(spec.container), 0.005);
}

}  // namespace
}  // namespace soilunit::assembly
