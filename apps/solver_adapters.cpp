// The serial solvers as the run loop sees them (apps/run_loop.hpp): springmass::Simulation and
// fem_reference::ExplicitSolver, each set up from the model (masses, held dofs, one pressure
// region per load) and nothing else: the rules of a run are the loop's.

#include "apps/run_loop.hpp"

#include "fem_reference/explicit_solver.hpp"
#include "fem_reference/membrane_fe.hpp"
#include "fem_reference/pressure_load.hpp"
#include "springmass/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace inflate_app {

namespace {

using CellFields = geometry::MembraneCellFields;  // the same fields for every solver

// What the model adds to either serial solver's own membrane: the point masses, the cables'
// lumped masses (mechanics/cable.hpp Eq C4) and their forces (as elastic forces: their energy is
// strain energy), and the held dofs. One path for both solvers.
template <class Solver>
void attach_model(const Model& m, Solver& solver) {
  for (const auto& [node, mass] : m.point_masses) solver.add_node_mass(node, mass);
  if (!m.cables.empty()) {
    std::vector<double> cable_mass(m.mesh.num_nodes(), 0.0);
    m.cables.add_lumped_masses(cable_mass);
    for (int i = 0; i < m.mesh.num_nodes(); ++i)
      if (cable_mass[i] > 0) solver.add_node_mass(i, cable_mass[i]);
    const mechanics::CableNetwork* cables = &m.cables;
    solver.set_elastic_forces([cables](const double* x, double* f) { return cables->add_forces(x, f); });
  }
  for (const auto& d : m.fixed_dofs) solver.fix_dof(d[0], d[1]);
}

// The stable bound of a solver's membrane and the cables together: each element's bound with its
// own share of the lumped mass is independent of the others (papers/derivations.md §3), so the
// bound of the whole is the smaller one (papers/cables.md, Eq C5).
double with_cables(const Model& m, double membrane_bound) { return std::min(membrane_bound, m.cables.stable_time_step()); }

class SpringmassAdapter final : public SolverAdapter {
 public:
  explicit SpringmassAdapter(const Model& m)
      // The bound at the start state: a folded start has strained fold zones (stiffer than at rest).
      : SolverAdapter(m),
        bound_(with_cables(m, springmass::stable_time_step(m.mesh, m.membrane, m.initial_positions))),
        sim_(m.mesh, m.initial_positions, m.membrane,
             time_step(m, bound_, m.cables.empty() ? "element eigenvalue bound of this mesh"
                                                   : "element eigenvalue bound of this mesh and its cables"),
             m.scene.damping_alpha) {
    attach_model(m, sim_);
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
  bool supports_resume() const override { return true; }
  void save_state(archive::Writer& w) const override { sim_.save_state(w); }
  void load_state(archive::Reader& r) override { sim_.load_state(r); }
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
                time_step(m, with_cables(m, fe_.stable_time_step()),
                          m.cables.empty() ? "FE element eigenvalue bound with the row-sum mass"
                                           : "FE element eigenvalue bound with the row-sum mass, and the cables'"),
                m.scene.damping_alpha) {
    attach_model(m, solver_);
    loads_.reserve(m.loads.size());
    for (const LoadRegion& load : m.loads) {
      loads_.push_back(std::make_unique<fem_reference::PressureLoad>(load.surface));
      solver_.add_pressure(loads_.back().get(), 0.0);
    }
  }
  std::string name() const override { return "fem"; }
  double dt() const override { return solver_.dt(); }
  double stable_bound() const override { return with_cables(model_, fe_.stable_time_step()); }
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
  bool supports_resume() const override { return true; }
  void save_state(archive::Writer& w) const override { solver_.save_state(w); }
  void load_state(archive::Reader& r) override { solver_.load_state(r); }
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
    if (m.mesh.num_triangles() == 0)
      throw SceneError(m.scene.file, "mesh.shape", "--solver fem needs a membrane (a scene of cables alone runs with springmass)");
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
