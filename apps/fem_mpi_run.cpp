#include "apps/fem_mpi_run.hpp"

#include "fem_reference/distributed_solver.hpp"

#include <algorithm>
#include <chrono>

namespace inflate_app {

namespace {

void check_fem_mpi_model(const Model& m) {
  const Scene& sc = m.scene;
  if (sc.has_gas) throw SceneError(sc.file, "gas", "the distributed FE run takes a prescribed pressure only");
  if (sc.has_contact) throw SceneError(sc.file, "contact", "the distributed FE run has no self-contact");
  if (!sc.cables.empty())
    throw SceneError(sc.file, "cables", "the distributed FE run has no cables (use inflate run, either solver)");
  if (!sc.body_forces.empty())
    throw SceneError(sc.file, sc.body_forces.front().name == "gravity" ? "gravity" : "body_forces",
                     "the distributed FE run has no body forces (use inflate run --solver fem)");
  if (!sc.stages.empty()) throw SceneError(sc.file, "stages", "the distributed FE run has no staged protocol (use inflate run --solver fem)");
  if (sc.kinetic_damping.on)
    throw SceneError(sc.file, "damping.kinetic", "the distributed FE run has no kinetic damping (use inflate run --solver fem)");
  for (const LoadRegion& r : m.loads)
    if (!r.surface.lids.empty()) throw SceneError(sc.file, "mesh.closures", "the distributed FE run has no lids");
  for (const HingeSpec& h : sc.hinges)
    throw SceneError(sc.file, "drives.hinges", h.drive ? "inflate_fem_mpi applies no hinge moments (use inflate run --solver fem)"
                                                       : "inflate_fem_mpi measures no hinges (use inflate run --solver fem)");
  if (m.membrane.strain != mechanics::StrainMeasure::green)
    throw SceneError(sc.file, "membrane.strain", "the FE model is the StVK (Green strain) membrane: use \"green\"");
}

class FemMpiAdapter final : public SolverAdapter {
 public:
  explicit FemMpiAdapter(const Model& m) : SolverAdapter(m) {
    check_fem_mpi_model(m);
    const auto t0 = std::chrono::steady_clock::now();
    // The bound needs the model, the step needs the bound: a provisional step, set before stepping.
    const double dt_scene = m.scene.time.dt;
    ex_ = std::make_unique<fem_reference::DistributedExplicitSolver>(m.mesh, m.membrane, m.initial_flat(),
                                                                      dt_scene > 0 ? dt_scene : 1.0, m.scene.damping_alpha);
    ex_->set_dt(time_step(m, ex_->stable_time_step(), "FE element eigenvalue bound with the row-sum mass"));
    for (const auto& [node, mass] : m.point_masses) ex_->add_node_mass(node, mass);
    for (const auto& d : m.fixed_dofs) ex_->fix_dof(d[0], d[1]);
    for (const LoadRegion& r : m.loads) ex_->add_pressure(r.surface.triangles, 0.0);
    masses_ = ex_->lumped_masses();  // with the point masses
    setup_time_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::string name() const override { return "fem_mpi"; }
  double dt() const override { return ex_->dt(); }
  double stable_bound() const override { return ex_->stable_time_step(); }
  const std::vector<double>& node_masses() const override { return masses_; }
  bool supports_extra_forces() const override { return false; }
  void set_extra_forces(ExtraForces) override {
    throw std::logic_error("the distributed FE run has no extra forces (refused by check_fem_mpi_model)");
  }
  void set_gauge_pressure(int load, double p) override { ex_->set_gauge_pressure(load, p); }
  void set_velocity_filter(mechanics::CentralDifference::VelocityFilter) override {
    throw std::logic_error("the distributed FE run has no contact (refused by check_fem_mpi_model)");
  }
  void set_body_force(const std::vector<double>& f) override {
    if (!f.empty()) throw std::logic_error("the distributed FE run has no body forces (refused by check_fem_mpi_model)");
  }
  void fix_dof(int, int) override { throw std::logic_error("the distributed FE run has no stages (refused by check_fem_mpi_model)"); }
  double kinetic_energy(const std::vector<int>&) const override {
    throw std::logic_error("the distributed FE run has no kinetic damping (refused by check_fem_mpi_model)");
  }
  void restart_from_rest() override {
    throw std::logic_error("the distributed FE run has no kinetic damping (refused by check_fem_mpi_model)");
  }
  // The observer sees the whole mesh: the owned values of every rank gathered (collective).
  void step(const Observer* observer) override {
    const auto t0 = std::chrono::steady_clock::now();
    if (!observer) {
      ex_->step(nullptr);
    } else {
      const Observer gather = [this, observer](const mechanics::StepView& local) {
        x_ = ex_->positions();
        v_prev_ = ex_->half_step_velocity();
        v_next_ = ex_->next_half_step_velocity();
        mechanics::StepView full = local;
        full.x = x_.data();
        full.v_prev_half = v_prev_.data();
        full.v_next_half = v_next_.data();
        (*observer)(full);
      };
      ex_->step(&gather);
    }
    step_time_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    x_valid_ = false;
  }
  const mechanics::EnergyBook& energy() const override { return ex_->energy(); }
  bool non_finite() const override { return ex_->non_finite(); }
  double relative_residual() const override { return ex_->relative_residual(); }
  double time() const override { return ex_->time(); }
  long steps_taken() const override { return ex_->steps_taken(); }
  const double* positions() override {
    if (!x_valid_) x_now_ = ex_->positions();
    x_valid_ = true;
    return x_now_.data();
  }
  std::vector<geometry::VtuField> cell_fields(const double*) const override { return {}; }
  bool root() const override { return ex_->rank() == 0; }
  bool writes_given_state() const override { return false; }
  std::string write_state(const std::string& dir, int index, const mechanics::StepView&) override {
    return ex_->write_state(dir, index);
  }
  void add_summary(nlohmann::json& summary) const override {
    const std::vector<int> cells = ex_->cells_per_rank();
    summary["ranks"] = ex_->n_ranks();
    summary["cells_per_rank"] = cells;
    summary["min_rank_cell_fraction"] =
        static_cast<double>(*std::min_element(cells.begin(), cells.end())) / model_.mesh.num_triangles();
  }
  void add_final_summary(nlohmann::json& summary) const override {
    summary["setup_wall_time_s"] = setup_time_;
    summary["step_wall_time_s"] = step_time_;  // rank 0's time inside step() (force assembly, exchange, update)
    summary["steps_per_s"] = step_time_ > 0 ? ex_->steps_taken() / step_time_ : 0.0;
    const std::array<double, 3> split = ex_->step_timings();
    summary["step_force_loop_wall_time_s"] = split[0];  // max over ranks
    summary["step_exchange_wall_time_s"] = split[1];    // max over ranks (includes waiting)
    summary["step_force_loop_cpu_time_s"] = split[2];   // max over ranks
  }

 private:
  std::unique_ptr<fem_reference::DistributedExplicitSolver> ex_;
  std::vector<double> masses_;
  std::vector<double> x_, v_prev_, v_next_;  // gathered at an observed step
  std::vector<double> x_now_;                // gathered x_n for positions()
  bool x_valid_ = false;
  double setup_time_ = 0, step_time_ = 0;
};

}  // namespace

std::unique_ptr<SolverAdapter> make_fem_mpi_adapter(const Model& model) { return std::make_unique<FemMpiAdapter>(model); }

}  // namespace inflate_app
