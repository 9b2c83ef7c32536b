// The deal.II side of distributed_solver.hpp: partition, fully distributed triangulation, the
// ghosted vectors whose local storage is the rank's flat node array, the step, gathers and the
// parallel VTU output.
#include "fem_reference/distributed_solver.hpp"

#include "geometry/vtu_writer.hpp"

#include "fem_reference/membrane_fe.hpp"
#include "fem_reference/pressure_load.hpp"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace fem_reference {

namespace {

constexpr int dim = 2;
constexpr int spacedim = 3;
using Vec = dealii::LinearAlgebra::distributed::Vector<double>;

double sum_all(double v, MPI_Comm comm) { return dealii::Utilities::MPI::sum(v, comm); }
double max_all(double v, MPI_Comm comm) { return dealii::Utilities::MPI::max(v, comm); }

}  // namespace

struct MpiSession::Impl {
  dealii::Utilities::MPI::MPI_InitFinalize mpi;
  Impl(int& argc, char**& argv) : mpi(argc, argv, 1) {}
};
MpiSession::MpiSession(int& argc, char**& argv) : impl_(std::make_unique<Impl>(argc, argv)) {}
MpiSession::~MpiSession() = default;
int MpiSession::rank() const { return static_cast<int>(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)); }
int MpiSession::size() const { return static_cast<int>(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)); }

struct DistributedExplicitSolver::Impl {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, n_ranks = 1;
  dealii::parallel::fullydistributed::Triangulation<dim, spacedim> tria{MPI_COMM_WORLD};
  dealii::FESystem<dim, spacedim> fe{dealii::FE_SimplexP<dim, spacedim>(1), spacedim};
  dealii::DoFHandler<dim, spacedim> dof_handler;
  std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partitioner;
  // Local node l (owned nodes first, then ghosts) = entries 3l..3l+2 of every vector's storage.
  Vec x, v, v_new, f, f_ext, X, mass, inv_mass;
  mechanics::EnergyBook energy;
  int n_owned_nodes = 0, n_local_nodes = 0, n_nodes = 0;
  std::vector<int> local_to_global;              // local node -> mesh node
  std::unordered_map<int, int> global_to_local;  // mesh node -> local node
  std::vector<unsigned> cell_active_index;       // local cell k -> active_cell_index in tria
  std::unique_ptr<MembraneFE> model;             // the owned cells, local node numbering
  std::vector<std::pair<PressureLoad, double>> loads;  // owned loaded faces, local numbering
  std::vector<std::array<int, 3>> cell_triangles;      // owned cells, mesh node triples
  std::map<std::array<int, 3>, int> cell_by_sorted_nodes;
  double dt = 0, alpha = 0, time = 0, dt_bound = 0;
  long step = 0;
  bool started = false, local_non_finite = false;

  int owned_local(int node) const {  // local index of an owned node, or -1
    const auto it = global_to_local.find(node);
    return it != global_to_local.end() && it->second < n_owned_nodes ? it->second : -1;
  }

  // Wall time inside step(): the local force loop and the exchange (compress + ghost update) [s].
  mutable double kernel_time = 0, exchange_time = 0;
  mutable double kernel_cpu_time = 0;  // CPU time of the force loop [s] (the work, also on a busy machine)

  // The internal forces (out) and the pressure forces (out_ext) of the owned cells and loaded
  // faces at the local positions xv, summed on owners.
  void assemble(const Vec& xv, Vec& out, Vec& out_ext) const {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const std::clock_t c0 = std::clock();
    out = 0.0;
    out_ext = 0.0;
    const double* xp = xv.begin();
    model->add_internal_forces(xp, out.begin());
    for (const auto& [load, p] : loads)
      if (p != 0) load.add_forces(p, xp, out_ext.begin());
    const auto t1 = clock::now();
    kernel_cpu_time += double(std::clock() - c0) / CLOCKS_PER_SEC;
    out.compress(dealii::VectorOperation::add);
    out_ext.compress(dealii::VectorOperation::add);
    kernel_time += std::chrono::duration<double>(t1 - t0).count();
    exchange_time += std::chrono::duration<double>(clock::now() - t1).count();
  }

  // The owned entries of a vector as a full #nodes*3 array on every rank.
  std::vector<double> gather(const Vec& vec) const {
    std::vector<int> nodes(local_to_global.begin(), local_to_global.begin() + n_owned_nodes);
    std::vector<double> vals(vec.begin(), vec.begin() + 3 * n_owned_nodes);
    const std::vector<std::vector<int>> all_nodes = dealii::Utilities::MPI::all_gather(comm, nodes);
    const std::vector<std::vector<double>> all_vals = dealii::Utilities::MPI::all_gather(comm, vals);
    std::vector<double> out(3 * std::size_t(n_nodes), 0.0);
    for (std::size_t r = 0; r < all_nodes.size(); ++r)
      for (std::size_t k = 0; k < all_nodes[r].size(); ++k)
        for (int c = 0; c < 3; ++c) out[3 * all_nodes[r][k] + c] = all_vals[r][3 * k + c];
    return out;
  }

  void scatter(const std::vector<double>& full, Vec& vec) const {  // owned and ghost entries
    double* p = vec.begin();
    for (int l = 0; l < n_local_nodes; ++l)
      for (int c = 0; c < 3; ++c) p[3 * l + c] = full[3 * std::size_t(local_to_global[l]) + c];
  }
};

DistributedExplicitSolver::DistributedExplicitSolver(const geometry::Mesh& mesh, const mechanics::Material& material,
                                                     mechanics::Wrinkling wrinkling, const std::vector<double>& x0,
                                                     double dt, double damping_alpha)
    : DistributedExplicitSolver(mesh,
                                [&] {
                                  mechanics::MembraneModel m;
                                  m.material = material;
                                  m.wrinkling = wrinkling;
                                  return m;
                                }(),
                                x0, dt, damping_alpha) {}

DistributedExplicitSolver::DistributedExplicitSolver(const geometry::Mesh& mesh, const mechanics::MembraneModel& model,
                                                     const std::vector<double>& x0, double dt, double damping_alpha)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.rank = static_cast<int>(dealii::Utilities::MPI::this_mpi_process(d.comm));
  d.n_ranks = static_cast<int>(dealii::Utilities::MPI::n_mpi_processes(d.comm));
  d.n_nodes = mesh.num_nodes();
  d.dt = dt;
  d.alpha = damping_alpha;
  if (static_cast<int>(x0.size()) != 3 * d.n_nodes)
    throw std::invalid_argument("DistributedExplicitSolver: x0 has " + std::to_string(x0.size()) +
                                " entries, expected " + std::to_string(3 * d.n_nodes));
  if (!(dt > 0)) throw std::invalid_argument("dt: must be > 0");
  if (!(damping_alpha >= 0)) throw std::invalid_argument("damping alpha: must be >= 0");
  // The checks of MembraneFE on the whole mesh (same data, so every rank throws alike).
  mechanics::validate(model, mesh.num_triangles());
  if (mesh.num_triangles() == 0) throw std::invalid_argument("DistributedExplicitSolver: mesh has no triangles");
  std::vector<bool> used(d.n_nodes, false);
  for (const auto& t : mesh.triangles)
    for (int v : t) {
      if (v < 0 || v >= d.n_nodes) throw std::invalid_argument("DistributedExplicitSolver: node index out of range");
      used[v] = true;
    }
  if (std::find(used.begin(), used.end(), false) != used.end())
    throw std::invalid_argument("DistributedExplicitSolver: a node is used by no triangle");
  {  // every rank must hold the same mesh (each builds it, e.g. through gmsh)
    double sum = 0;
    for (int i = 0; i < d.n_nodes; ++i)
      sum += (i + 1.0) * (mesh.positions[i][0] + 2 * mesh.positions[i][1] + 3 * mesh.positions[i][2]);
    for (int t = 0; t < mesh.num_triangles(); ++t)
      sum += (t + 1.0) * (mesh.triangles[t][0] + 3.0 * mesh.triangles[t][1] + 7.0 * mesh.triangles[t][2]);
    if (max_all(sum, d.comm) != -max_all(-sum, d.comm))
      throw std::invalid_argument("DistributedExplicitSolver: the ranks were given different meshes");
  }

  std::vector<std::array<int, 3>> local_cells;
  std::vector<int> local_parts;  // part of each owned cell
  try {
    {  // serial triangulation (vertex i = node i, cell c = triangle c), METIS partition, description
      std::vector<dealii::Point<spacedim>> vertices(d.n_nodes);
      for (int i = 0; i < d.n_nodes; ++i)
        vertices[i] = dealii::Point<spacedim>(mesh.positions[i][0], mesh.positions[i][1], mesh.positions[i][2]);
      std::vector<dealii::CellData<dim>> cell_data(mesh.num_triangles(), dealii::CellData<dim>(3));
      for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int k = 0; k < 3; ++k) cell_data[t].vertices[k] = mesh.triangles[t][k];
      dealii::Triangulation<dim, spacedim> serial;
      serial.create_triangulation(vertices, cell_data, dealii::SubCellData());
      dealii::GridTools::partition_triangulation(d.n_ranks, serial);
      const auto description =
          dealii::TriangulationDescription::Utilities::create_description_from_triangulation(serial, d.comm);
      d.tria.create_triangulation(description);
    }
    d.dof_handler.reinit(d.tria);
    d.dof_handler.distribute_dofs(d.fe);
    const dealii::IndexSet owned = d.dof_handler.locally_owned_dofs();
    const dealii::IndexSet active = dealii::DoFTools::extract_locally_active_dofs(d.dof_handler);
    d.partitioner = std::make_shared<dealii::Utilities::MPI::Partitioner>(owned, active, d.comm);
    if (owned.n_elements() % 3 != 0 || d.partitioner->n_ghost_indices() % 3 != 0)
      throw std::runtime_error("DoF ranges are not whole nodes");
    d.n_owned_nodes = static_cast<int>(owned.n_elements() / 3);
    d.n_local_nodes = d.n_owned_nodes + static_cast<int>(d.partitioner->n_ghost_indices() / 3);
    d.local_to_global.assign(d.n_local_nodes, -1);
    std::vector<dealii::types::global_dof_index> dofs(d.fe.n_dofs_per_cell());
    for (const auto& cell : d.dof_handler.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      const auto t = static_cast<int>(cell->id().get_coarse_cell_id());  // = triangle index
      if (t < 0 || t >= mesh.num_triangles()) throw std::runtime_error("coarse cell id is no triangle");
      cell->get_dof_indices(dofs);
      std::array<int, 3> local{};
      for (unsigned a = 0; a < 3; ++a) {
        const int node = mesh.triangles[t][a];
        const dealii::Point<spacedim>& p = cell->vertex(a);
        if (p[0] != mesh.positions[node][0] || p[1] != mesh.positions[node][1] || p[2] != mesh.positions[node][2])
          throw std::runtime_error("cell vertex order differs from the triangle's");
        const auto g0 = dofs[d.fe.component_to_system_index(0, a)];
        for (unsigned c = 1; c < 3; ++c)
          if (dofs[d.fe.component_to_system_index(c, a)] != g0 + c)
            throw std::runtime_error("the DoFs of a vertex are not consecutive");
        const unsigned li = d.partitioner->global_to_local(g0);
        if (li % 3 != 0) throw std::runtime_error("vertex DoFs do not start a node triple");
        const int l = static_cast<int>(li / 3);
        if (d.local_to_global[l] >= 0 && d.local_to_global[l] != node) throw std::runtime_error("two nodes share DoFs");
        d.local_to_global[l] = node;
        d.global_to_local[node] = l;
        local[a] = l;
      }
      local_cells.push_back(local);
      local_parts.push_back(model.part_of(t));
      d.cell_triangles.push_back(mesh.triangles[t]);
      d.cell_active_index.push_back(cell->active_cell_index());
      std::array<int, 3> key = mesh.triangles[t];
      std::sort(key.begin(), key.end());
      d.cell_by_sorted_nodes[key] = static_cast<int>(local_cells.size()) - 1;
    }
    for (int l = 0; l < d.n_local_nodes; ++l)
      if (d.local_to_global[l] < 0) throw std::runtime_error("a locally active DoF lies on no owned cell");
  } catch (const dealii::ExceptionBase& e) {
    throw std::runtime_error(std::string("DistributedExplicitSolver: deal.II: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("DistributedExplicitSolver: ") + e.what());
  }

  // The rank's model: its owned cells on their local nodes.
  geometry::Mesh sub;
  sub.positions.resize(d.n_local_nodes);
  for (int l = 0; l < d.n_local_nodes; ++l) sub.positions[l] = mesh.positions[d.local_to_global[l]];
  sub.triangles = local_cells;
  if (dealii::Utilities::MPI::min(static_cast<int>(sub.triangles.size()), d.comm) == 0)
    throw std::runtime_error("DistributedExplicitSolver: a rank owns no cell (more ranks than the mesh allows)");
  mechanics::MembraneModel sub_model = model;
  if (!model.parts.empty()) sub_model.element_part = local_parts;
  d.model = std::make_unique<MembraneFE>(sub, sub_model);
  d.dt_bound = -max_all(-d.model->stable_time_step(), d.comm);

  for (Vec* vec : {&d.x, &d.v, &d.v_new, &d.f, &d.f_ext, &d.X, &d.mass, &d.inv_mass}) vec->reinit(d.partitioner);
  d.scatter(x0, d.x);
  {
    std::vector<double> ref(3 * std::size_t(d.n_nodes));
    for (int i = 0; i < d.n_nodes; ++i)
      for (int c = 0; c < 3; ++c) ref[3 * i + c] = mesh.positions[i][c];
    d.scatter(ref, d.X);
  }
  const std::vector<double>& m_local = d.model->lumped_masses();  // partial row sums of this rank
  for (int l = 0; l < d.n_local_nodes; ++l)
    for (int c = 0; c < 3; ++c) d.mass.local_element(3 * l + c) = m_local[l];
  d.mass.compress(dealii::VectorOperation::add);
  for (int i = 0; i < 3 * d.n_owned_nodes; ++i) d.inv_mass.local_element(i) = 1.0 / d.mass.local_element(i);
  d.x.update_ghost_values();
  d.energy.initial_strain = sum_all(d.model->strain_energy(d.x.begin()), d.comm);
  d.energy.strain = d.energy.initial_strain;
}

DistributedExplicitSolver::~DistributedExplicitSolver() = default;

void DistributedExplicitSolver::fix_dof(int node, int component) {
  const int l = impl_->owned_local(node);
  if (l >= 0) impl_->inv_mass.local_element(3 * l + component) = 0.0;
}

void DistributedExplicitSolver::add_node_mass(int node, double m) {
  if (impl_->started) throw std::logic_error("DistributedExplicitSolver::add_node_mass: the run has started");
  if (!(m >= 0)) throw std::invalid_argument("DistributedExplicitSolver::add_node_mass: mass must be >= 0");
  const int l = impl_->owned_local(node);
  if (l < 0) return;
  // As mechanics::CentralDifference::add_node_mass: the mass (the energy book reads it) and the
  // inverse of the free dofs.
  for (int c = 0; c < 3; ++c) {
    double& mass = impl_->mass.local_element(3 * l + c);
    mass += m;
    double& im = impl_->inv_mass.local_element(3 * l + c);
    if (im != 0) im = 1.0 / mass;
  }
}

int DistributedExplicitSolver::add_pressure(const std::vector<std::array<int, 3>>& faces, double p) {
  Impl& d = *impl_;
  std::vector<std::array<int, 3>> mine;
  for (const auto& face : faces) {
    std::array<int, 3> key = face;
    std::sort(key.begin(), key.end());
    if (!d.cell_by_sorted_nodes.count(key)) continue;
    mine.push_back({d.global_to_local.at(face[0]), d.global_to_local.at(face[1]), d.global_to_local.at(face[2])});
  }
  const double found = sum_all(static_cast<double>(mine.size()), d.comm);
  if (found != static_cast<double>(faces.size()))
    throw std::invalid_argument("DistributedExplicitSolver::add_pressure: " +
                                std::to_string(faces.size() - static_cast<std::size_t>(found)) + " of " +
                                std::to_string(faces.size()) +
                                " loaded faces are no mesh triangles (lids are not supported distributed)");
  d.loads.emplace_back(PressureLoad(std::move(mine)), p);
  return static_cast<int>(d.loads.size()) - 1;
}

void DistributedExplicitSolver::set_gauge_pressure(int k, double p) { impl_->loads.at(k).second = p; }

void DistributedExplicitSolver::set_dt(double dt) {
  if (impl_->started) throw std::logic_error("DistributedExplicitSolver::set_dt: the run has started");
  if (!(dt > 0)) throw std::invalid_argument("dt: must be > 0");
  impl_->dt = dt;
}

void DistributedExplicitSolver::step(const std::function<void(const mechanics::StepView&)>* observer) {
  Impl& d = *impl_;
  d.assemble(d.x, d.f, d.f_ext);
  const int n = 3 * d.n_owned_nodes;
  // The shared kernel of Eq 11 (mechanics/central_difference.hpp) on the owned dofs; the energy
  // sums of the ranks are added.
  const double* m = d.mass.begin();
  const bool first = !d.started;
  mechanics::StepSums local = mechanics::central_difference_velocities(
      static_cast<std::size_t>(n), d.f.begin(), d.f_ext.begin(), nullptr, d.inv_mass.begin(),
      [m](std::size_t i) { return m[i]; }, d.v.begin(), d.v_new.begin(), d.dt, d.alpha, !d.started);
  d.started = true;
  const double sums[8] = {local.kinetic2, local.kinetic2_balance, local.ext_old,     local.ext_new,
                          local.extra_old, local.extra_new,        local.damping_old, local.damping_new};
  double all[8];
  dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(sums, 8), d.comm, dealii::ArrayView<double>(all, 8));
  const mechanics::StepSums total{all[0], all[1], all[2], all[3], all[4], all[5], all[6], all[7]};
  mechanics::book_step(d.energy, total, d.dt, d.alpha, first, first);
  if (!std::isfinite(total.kinetic2)) d.local_non_finite = true;  // a sum over every dof of every rank
  if (observer) {
    d.energy.strain = sum_all(d.model->strain_energy(d.x.begin()), d.comm);
    mechanics::StepView view;  // owned dofs of this rank only (local numbering)
    view.time = d.time;
    view.step = d.step;
    view.x = d.x.begin();
    view.v_prev_half = d.v.begin();
    view.v_next_half = d.v_new.begin();
    view.dt = d.dt;
    (*observer)(view);
  }
  double *x = d.x.begin(), *v = d.v.begin();
  const double* vn = d.v_new.begin();
  for (int i = 0; i < n; ++i) {
    v[i] = vn[i];
    x[i] += d.dt * v[i];
  }
  const auto t0 = std::chrono::steady_clock::now();
  d.x.update_ghost_values();
  d.exchange_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  d.time += d.dt;
  ++d.step;
}

const mechanics::EnergyBook& DistributedExplicitSolver::energy() const { return impl_->energy; }

double DistributedExplicitSolver::time() const { return impl_->time; }
long DistributedExplicitSolver::steps_taken() const { return impl_->step; }
double DistributedExplicitSolver::dt() const { return impl_->dt; }
double DistributedExplicitSolver::stable_time_step() const { return impl_->dt_bound; }

std::vector<double> DistributedExplicitSolver::positions() const { return impl_->gather(impl_->x); }
std::vector<double> DistributedExplicitSolver::half_step_velocity() const { return impl_->gather(impl_->v); }
std::vector<double> DistributedExplicitSolver::next_half_step_velocity() const { return impl_->gather(impl_->v_new); }

std::vector<double> DistributedExplicitSolver::lumped_masses() const {
  const std::vector<double> m3 = impl_->gather(impl_->mass);
  std::vector<double> m(impl_->n_nodes);
  for (int i = 0; i < impl_->n_nodes; ++i) m[i] = m3[3 * i];
  return m;
}

std::vector<double> DistributedExplicitSolver::forces(const std::vector<double>& x) const {
  const Impl& d = *impl_;
  if (static_cast<int>(x.size()) != 3 * d.n_nodes) throw std::invalid_argument("forces: x has the wrong size");
  Vec xv(d.partitioner), fv(d.partitioner), fe(d.partitioner);
  d.scatter(x, xv);
  xv.update_ghost_values();
  d.assemble(xv, fv, fe);
  fv += fe;
  return d.gather(fv);
}

double DistributedExplicitSolver::volume(int k) const {
  return sum_all(impl_->loads.at(k).first.volume(impl_->x.begin()), impl_->comm);
}

double DistributedExplicitSolver::strain_energy() const {
  return sum_all(impl_->model->strain_energy(impl_->x.begin()), impl_->comm);
}

double DistributedExplicitSolver::kinetic_energy() const {
  const Impl& d = *impl_;
  double e = 0;
  for (int i = 0; i < 3 * d.n_owned_nodes; ++i) e += 0.5 * d.mass.local_element(i) * d.v.local_element(i) * d.v.local_element(i);
  return sum_all(e, d.comm);
}

double DistributedExplicitSolver::max_speed() const {
  const Impl& d = *impl_;
  double v2 = 0;
  for (int l = 0; l < d.n_owned_nodes; ++l) {
    double s = 0;
    for (int c = 0; c < 3; ++c) s += d.v.local_element(3 * l + c) * d.v.local_element(3 * l + c);
    v2 = std::max(v2, s);
  }
  return std::sqrt(max_all(v2, d.comm));
}

double DistributedExplicitSolver::max_displacement() const {
  const Impl& d = *impl_;
  double u2 = 0, finite = 0;
  for (int l = 0; l < d.n_owned_nodes; ++l) {
    double s = 0;
    for (int c = 0; c < 3; ++c) {
      const double u = d.x.local_element(3 * l + c) - d.X.local_element(3 * l + c);
      s += u * u;
      finite += u;
    }
    u2 = std::max(u2, s);
  }
  // a NaN would be lost by max: report it as NaN on every rank
  if (sum_all(std::isfinite(finite) ? 0.0 : 1.0, d.comm) > 0) return std::nan("");
  return std::sqrt(max_all(u2, d.comm));
}

bool DistributedExplicitSolver::non_finite() const {
  return sum_all(impl_->local_non_finite ? 1.0 : 0.0, impl_->comm) > 0;
}

std::array<double, 3> DistributedExplicitSolver::step_timings() const {
  return {max_all(impl_->kernel_time, impl_->comm), max_all(impl_->exchange_time, impl_->comm),
          max_all(impl_->kernel_cpu_time, impl_->comm)};
}

int DistributedExplicitSolver::rank() const { return impl_->rank; }
int DistributedExplicitSolver::n_ranks() const { return impl_->n_ranks; }

std::vector<int> DistributedExplicitSolver::cells_per_rank() const {
  return dealii::Utilities::MPI::all_gather(impl_->comm, static_cast<int>(impl_->cell_triangles.size()));
}

double DistributedExplicitSolver::relative_residual() const {
  const Impl& d = *impl_;
  double r2 = 0, e2 = 0;
  for (int i = 0; i < 3 * d.n_owned_nodes; ++i) {
    if (d.inv_mass.local_element(i) == 0) continue;
    const double r = d.f.local_element(i) + d.f_ext.local_element(i);
    r2 += r * r;
    e2 += d.f_ext.local_element(i) * d.f_ext.local_element(i);
  }
  r2 = sum_all(r2, d.comm);
  e2 = sum_all(e2, d.comm);
  return e2 > 0 ? std::sqrt(r2 / e2) : std::sqrt(r2);
}

std::string DistributedExplicitSolver::write_state(const std::string& dir, int index) {
  Impl& d = *impl_;
  namespace fs = std::filesystem;
  if (d.rank == 0) fs::create_directories(fs::path(dir) / "states");
  MPI_Barrier(d.comm);
  // Called between the two updates of a step (from its observer): v = v_{n-1/2}, v_new = v_{n+1/2}.
  Vec u(d.partitioner), vel(d.partitioner), acc(d.partitioner);
  for (int i = 0; i < 3 * d.n_owned_nodes; ++i) {
    u.local_element(i) = d.x.local_element(i) - d.X.local_element(i);
    vel.local_element(i) = 0.5 * (d.v.local_element(i) + d.v_new.local_element(i));
    acc.local_element(i) = (d.v_new.local_element(i) - d.v.local_element(i)) / d.dt;
  }
  u.update_ghost_values();
  vel.update_ghost_values();
  acc.update_ghost_values();
  // Each rank writes its owned cells over its local nodes (owned and ghost: the vectors' local
  // storage) with geometry::write_vtu and the cell fields every solver writes
  // (geometry::MembraneCellFields) plus "rank"; rank 0 writes the .pvtu record of the pieces.
  std::vector<geometry::Vec3> points(d.n_local_nodes);
  geometry::VtuField disp{"displacement", 3, {}}, velocity{"velocity", 3, {}}, accel{"acceleration", 3, {}};
  for (int l = 0; l < d.n_local_nodes; ++l) {
    for (int c = 0; c < 3; ++c) {
      points[l][c] = d.x.local_element(3 * l + c) - u.local_element(3 * l + c);  // the reference (x ghosts are current)
      disp.values.push_back(u.local_element(3 * l + c));
      velocity.values.push_back(vel.local_element(3 * l + c));
      accel.values.push_back(acc.local_element(3 * l + c));
    }
  }
  std::vector<std::array<int, 3>> cells;
  cells.reserve(d.cell_triangles.size());
  for (const auto& t : d.cell_triangles) cells.push_back({d.global_to_local.at(t[0]), d.global_to_local.at(t[1]), d.global_to_local.at(t[2])});
  geometry::MembraneCellFields fields;
  geometry::VtuField rank_id{"rank", 1, {}};
  const double* xp = d.x.begin();
  for (int k = 0; k < d.model->num_cells(); ++k) {
    int state = 0;
    const std::array<double, 3> S = d.model->element_stress(xp, k, &state);
    const auto frame = d.model->element_frame(k);
    fields.add(geometry::in_plane_to_global(frame[0], frame[1], d.model->element_strain(xp, k), true),
               geometry::in_plane_to_global(frame[0], frame[1], S, false), S, state);
    rank_id.values.push_back(d.rank);
  }
  std::vector<geometry::VtuField> cell_fields = fields.fields();
  cell_fields.push_back(rank_id);
  const std::vector<geometry::VtuField> point_fields = {disp, velocity, accel};
  char stem[64];
  std::snprintf(stem, sizeof stem, "state_%04d", index);
  const fs::path states = fs::path(dir) / "states";
  geometry::write_vtu((states / (std::string(stem) + "." + std::to_string(d.rank) + ".vtu")).string(), points, cells,
                      point_fields, cell_fields);
  MPI_Barrier(d.comm);
  if (d.rank == 0) {
    std::vector<std::string> pieces;
    for (int r = 0; r < d.n_ranks; ++r) pieces.push_back(std::string(stem) + "." + std::to_string(r) + ".vtu");
    geometry::write_pvtu((states / (std::string(stem) + ".pvtu")).string(), pieces, point_fields, cell_fields);
  }
  return "states/" + std::string(stem) + ".pvtu";
}

}  // namespace fem_reference
