// The deal.II side of membrane_fe.hpp: Triangulation<2,3> from a geometry::Mesh, DoFHandler with
// FESystem(FE_SimplexP<2,3>(1), 3), reference-cell shape gradients and JxW from FEValues (one
// QGaussSimplex point per cell: P1 gradients are constant), and the StVK membrane kernel.
#include "fem_reference/membrane_fe.hpp"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/grid/reference_cell.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fem_reference {

namespace {

constexpr int dim = 2;
constexpr int spacedim = 3;
using Vec = dealii::Tensor<1, spacedim>;
using Mat = dealii::Tensor<2, spacedim>;

}  // namespace

struct MembraneFE::Impl {
  // Per-cell constants of the reference configuration.
  struct Cell {
    std::array<int, 9> flat;   // local DoF i -> flat index into x / f (through the DoF map)
    std::array<Vec, 3> grad;   // grad N_a on the reference cell (a = base shape index = vertex)
    Mat P;                     // tangent projector I - n n^T of the reference cell
    double volume = 0;         // A t [m^3]
  };

  dealii::Triangulation<dim, spacedim> tria;
  dealii::FESystem<dim, spacedim> fe{dealii::FE_SimplexP<dim, spacedim>(1), spacedim};
  dealii::DoFHandler<dim, spacedim> dof_handler;
  std::vector<int> dof_to_flat;        // global DoF -> 3*node + component
  std::array<int, 9> local_component;  // local DoF i -> component (same for every cell)
  std::array<int, 9> local_vertex;     // local DoF i -> base shape function = cell vertex
  std::vector<Cell> cells;
  double lambda = 0;  // lambda' = nu E / (1 - nu^2) [Pa]
  double mu = 0;      // E / (2 (1 + nu)) [Pa]
  int n_nodes = 0;

  // F, then S, at x for one cell.
  void kinematics(const Cell& c, const double* x, Mat& F, Mat& E) const {
    F = 0;
    for (int i = 0; i < 9; ++i) {
      const double xi = x[c.flat[i]];
      const Vec& g = c.grad[local_vertex[i]];
      const int r = local_component[i];
      for (int j = 0; j < spacedim; ++j) F[r][j] += xi * g[j];
    }
    E = 0.5 * (dealii::transpose(F) * F - c.P);
  }
};

MembraneFE::MembraneFE(const geometry::Mesh& mesh, const springmass::Material& m)
    : impl_(std::make_unique<Impl>()) {
  springmass::validate(m);
  Impl& d = *impl_;
  const int n = mesh.num_nodes();
  if (mesh.num_triangles() == 0) throw std::invalid_argument("MembraneFE: mesh has no triangles");
  std::vector<bool> used(n, false);
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (v < 0 || v >= n)
        throw std::invalid_argument("MembraneFE: triangle " + std::to_string(t) +
                                    " has node index " + std::to_string(v) + " out of range");
      used[v] = true;
    }
  for (int i = 0; i < n; ++i)
    if (!used[i])
      throw std::invalid_argument("MembraneFE: node " + std::to_string(i) +
                                  " is used by no triangle");
  d.n_nodes = n;
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  d.lambda = nu * E / (1 - nu * nu);
  d.mu = E / (2 * (1 + nu));

  try {
    std::vector<dealii::Point<spacedim>> vertices(n);
    for (int i = 0; i < n; ++i)
      vertices[i] = dealii::Point<spacedim>(mesh.positions[i][0], mesh.positions[i][1],
                                            mesh.positions[i][2]);
    std::vector<dealii::CellData<dim>> cell_data(mesh.num_triangles(), dealii::CellData<dim>(3));
    for (int t = 0; t < mesh.num_triangles(); ++t)
      for (int k = 0; k < 3; ++k) cell_data[t].vertices[k] = mesh.triangles[t][k];
    d.tria.create_triangulation(vertices, cell_data, dealii::SubCellData());

    d.dof_handler.reinit(d.tria);
    d.dof_handler.distribute_dofs(d.fe);
    for (unsigned i = 0; i < d.fe.n_dofs_per_cell(); ++i) {
      const auto ci = d.fe.system_to_component_index(i);
      d.local_component[i] = static_cast<int>(ci.first);
      d.local_vertex[i] = static_cast<int>(ci.second);  // FE_SimplexP(1): shape a = vertex a
    }

    const dealii::MappingFE<dim, spacedim> mapping(dealii::FE_SimplexP<dim, spacedim>(1));
    const dealii::QGaussSimplex<dim> quadrature(1);
    dealii::FEValues<dim, spacedim> fe_values(
        mapping, d.fe, quadrature,
        dealii::update_gradients | dealii::update_JxW_values | dealii::update_normal_vectors);
    d.dof_to_flat.assign(d.dof_handler.n_dofs(), -1);
    d.cells.resize(d.tria.n_active_cells());
    std::vector<dealii::types::global_dof_index> dofs(d.fe.n_dofs_per_cell());
    for (const auto& cell : d.dof_handler.active_cell_iterators()) {
      const unsigned c = cell->active_cell_index();
      for (unsigned k = 0; k < 3; ++k)
        if (static_cast<int>(cell->vertex_index(k)) != mesh.triangles[c][k])
          throw std::runtime_error("deal.II cell " + std::to_string(c) + " vertex " +
                                   std::to_string(k) + " is not the triangle's node");
      fe_values.reinit(cell);
      cell->get_dof_indices(dofs);
      Impl::Cell& cd = d.cells[c];
      for (unsigned i = 0; i < dofs.size(); ++i) {
        const int flat = 3 * mesh.triangles[c][d.local_vertex[i]] + d.local_component[i];
        int& map = d.dof_to_flat[dofs[i]];
        if (map >= 0 && map != flat)
          throw std::runtime_error("DoF " + std::to_string(dofs[i]) + " maps to two nodes");
        map = flat;
        cd.flat[i] = flat;
        // the gradient of the vector shape function i in its nonzero component is grad N_a
        if (d.local_component[i] == 0)
          cd.grad[d.local_vertex[i]] = fe_values.shape_grad_component(i, 0, 0);
      }
      const double area = fe_values.JxW(0);
      if (!(area > 0))
        throw std::invalid_argument("MembraneFE: triangle " + std::to_string(c) +
                                    " is degenerate");
      cd.volume = area * m.thickness;
      const Vec nrm = fe_values.normal_vector(0);
      cd.P = dealii::unit_symmetric_tensor<spacedim>() - dealii::outer_product(nrm, nrm);
    }
    for (std::size_t g = 0; g < d.dof_to_flat.size(); ++g)
      if (d.dof_to_flat[g] < 0) throw std::runtime_error("DoF " + std::to_string(g) + " unmapped");
  } catch (const dealii::ExceptionBase& e) {
    throw std::runtime_error(std::string("MembraneFE: deal.II rejected the mesh: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("MembraneFE: ") + e.what());
  }
}

MembraneFE::~MembraneFE() = default;
MembraneFE::MembraneFE(MembraneFE&&) noexcept = default;
MembraneFE& MembraneFE::operator=(MembraneFE&&) noexcept = default;

void MembraneFE::add_internal_forces(const double* x, double* f) const {
  const Impl& d = *impl_;
  Mat F, E;
  for (const Impl::Cell& c : d.cells) {
    d.kinematics(c, x, F, E);
    const Mat S = (d.lambda * dealii::trace(E)) * c.P + (2 * d.mu) * E;
    const Mat FS = F * S;
    std::array<Vec, 3> fa;
    for (int a = 0; a < 3; ++a) fa[a] = -c.volume * (FS * c.grad[a]);
    for (int i = 0; i < 9; ++i) f[c.flat[i]] += fa[d.local_vertex[i]][d.local_component[i]];
  }
}

double MembraneFE::strain_energy(const double* x) const {
  const Impl& d = *impl_;
  Mat F, E;
  double w = 0;
  for (const Impl::Cell& c : d.cells) {
    d.kinematics(c, x, F, E);
    const double tr = dealii::trace(E);
    w += c.volume * (0.5 * d.lambda * tr * tr + d.mu * dealii::scalar_product(E, E));
  }
  return w;
}

int MembraneFE::num_nodes() const { return impl_->n_nodes; }
int MembraneFE::num_cells() const { return static_cast<int>(impl_->cells.size()); }
const std::vector<int>& MembraneFE::dof_to_flat_index() const { return impl_->dof_to_flat; }

}  // namespace fem_reference
