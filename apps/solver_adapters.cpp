// The serial solvers as the run loop sees them (apps/run_loop.hpp): springmass::Simulation and
// fem_reference::ExplicitSolver, each set up from the model (masses, held dofs, one pressure
// region per load) and nothing else: the rules of a run are the loop's.

#include "apps/run_loop.hpp"

#include "fem_reference/explicit_solver.hpp"
#include "fem_reference/membrane_fe.hpp"
#include "fem_reference/pressure_load.hpp"
#include "springmass/simulation.hpp"

#include <cmath>
#include <memory>

namespace inflate_app {

namespace {

using CellFields = geometry::MembraneCellFields;  // the same fields for every solver

class SpringmassAdapter final : public SolverAdapter {
 public:
  explicit SpringmassAdapter(const Model& m)
      // The bound at the start state: a folded start has strained fold zones (stiffer than at rest).
      : SolverAdapter(m),
        bound_(springmass::stable_time_step(m.mesh, m.membrane, m.initial_positions)),
        sim_(m.mesh, m.initial_positions, m.membrane,
             time_step(m, bound_, "element eigenvalue bound of this mesh"), m.scene.damping_alpha) {
    for (const auto& [node, mass] : m.point_masses) sim_.add_node_mass(node, mass);
    for (const auto& d : m.fixed_dofs) sim_.fix_dof(d[0], d[1]);
    for (const LoadRegion& load : m.loads) {
      springmass::PressureRegion r;
      r.name = load.name;
      r.triangles = load.surface.triangles;
      r.lids = load.surface.lids;
      sim_.add_pressure_region(std::move(r));
    }
  }
  std::string name() const override { return "springmass"; }
  double dt() const override { return sim_.dt(); }
  double stable_bound() const override { return bound_; }
  const std::vector<double>& node_masses() const override { return sim_.masses(); }
  void set_extra_forces(ExtraForces fn) override { sim_.set_extra_forces(std::move(fn)); }
  void set_gauge_pressure(int load, double p) override { sim_.set_gauge_pressure(load, p); }
  void set_body_force(const std::vector<double>& f) override { sim_.set_body_force(f); }
  void fix_dof(int node, int component) override { sim_.fix_dof(node, component); }
  double kinetic_energy(const std::vector<int>& nodes) const override { return sim_.kinetic_energy(nodes); }
  void restart_from_rest() override { sim_.restart_from_rest(); }
  void set_velocity_filter(mechanics::CentralDifference::VelocityFilter f) override { sim_.set_velocity_filter(std::move(f)); }
  void step(const Observer* observer) override { sim_.step(observer); }
  const mechanics::EnergyBook& energy() const override { return sim_.energy(); }
  bool non_finite() const override { return sim_.non_finite(); }
  double relative_residual() const override { return sim_.relative_residual(); }
  double time() const override { return sim_.time(); }
  long steps_taken() const override { return sim_.steps_taken(); }
  const double* positions() override { return sim_.positions().data(); }
  std::vector<geometry::VtuField> cell_fields(const double* x) const override {
    CellFields c;
    const springmass::Membrane& mb = sim_.membrane();
    for (int e = 0; e < mb.num_elements(); ++e) {
      const springmass::ElementState s = mb.element_state(x, e);
      c.add(springmass::local_to_global(mb.frames()[e], s.strain, true),
            springmass::local_to_global(mb.frames()[e], s.stress, false), s.stress, static_cast<int>(s.state));
    }
    return c.fields();
  }

 private:
  double bound_;
  springmass::Simulation sim_;
};

class FemAdapter final : public SolverAdapter {
 public:
  explicit FemAdapter(const Model& m)
      : SolverAdapter(m), fe_(checked_model(m)),
        solver_(fe_, m.initial_flat(),
                time_step(m, fe_.stable_time_step(), "FE element eigenvalue bound with the row-sum mass"),
                m.scene.damping_alpha) {
    for (const auto& [node, mass] : m.point_masses) solver_.add_node_mass(node, mass);
    for (const auto& d : m.fixed_dofs) solver_.fix_dof(d[0], d[1]);
    loads_.reserve(m.loads.size());
    for (const LoadRegion& load : m.loads) {
      loads_.push_back(std::make_unique<fem_reference::PressureLoad>(load.surface));
      solver_.add_pressure(loads_.back().get(), 0.0);
    }
  }
  std::string name() const override { return "fem"; }
  double dt() const override { return solver_.dt(); }
  double stable_bound() const override { return fe_.stable_time_step(); }
  const std::vector<double>& node_masses() const override { return solver_.masses(); }
  void set_extra_forces(ExtraForces fn) override { solver_.set_extra_forces(std::move(fn)); }
  void set_gauge_pressure(int load, double p) override { solver_.set_gauge_pressure(load, p); }
  void set_body_force(const std::vector<double>& f) override { solver_.set_body_force(f); }
  void fix_dof(int node, int component) override { solver_.fix_dof(node, component); }
  double kinetic_energy(const std::vector<int>& nodes) const override { return solver_.kinetic_energy(nodes); }
  void restart_from_rest() override { solver_.restart_from_rest(); }
  void set_velocity_filter(mechanics::CentralDifference::VelocityFilter f) override {
    solver_.set_velocity_filter(std::move(f));
  }
  void step(const Observer* observer) override { solver_.step(observer); }
  const mechanics::EnergyBook& energy() const override { return solver_.energy(); }
  bool non_finite() const override { return solver_.non_finite(); }
  double relative_residual() const override { return solver_.relative_residual(); }
  double time() const override { return solver_.time(); }
  long steps_taken() const override { return solver_.steps_taken(); }
  const double* positions() override { return solver_.positions().data(); }
  std::vector<geometry::VtuField> cell_fields(const double* x) const override {
    CellFields c;
    for (int e = 0; e < fe_.num_cells(); ++e) {
      int state = 0;
      const std::array<double, 3> S = fe_.element_stress(x, e, &state);
      const auto fr = fe_.element_frame(e);
      c.add(geometry::in_plane_to_global(fr[0], fr[1], fe_.element_strain(x, e), true),
            geometry::in_plane_to_global(fr[0], fr[1], S, false), S, state);
    }
    return c.fields();
  }

 private:
  static fem_reference::MembraneFE checked_model(const Model& m) {
    if (m.membrane.strain != mechanics::StrainMeasure::green)
      throw SceneError(m.scene.file, "membrane.strain", "--solver fem is the StVK (Green strain) membrane: use \"green\"");
    return fem_reference::MembraneFE(m.mesh, m.membrane);
  }
  fem_reference::MembraneFE fe_;
  fem_reference::ExplicitSolver solver_;
  std::vector<std::unique_ptr<fem_reference::PressureLoad>> loads_;
};

}  // namespace

std::unique_ptr<SolverAdapter> make_adapter(const Model& model, const std::string& solver) {
  if (solver == "springmass") return std::make_unique<SpringmassAdapter>(model);
  if (solver == "fem") return std::make_unique<FemAdapter>(model);
  throw SceneError("--solver", "", "\"" + solver + "\" is not a solver (springmass, fem)");
}

}  // namespace inflate_app
