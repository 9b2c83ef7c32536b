// The deal.II side of membrane_fe.hpp: Triangulation<2,3> from a geometry::Mesh, DoFHandler with
// FESystem(FE_SimplexP<2,3>(1), 3), reference-cell shape gradients and JxW from FEValues (one
// QGaussSimplex point per cell: P1 gradients are constant), the row-sum lumped mass from the
// consistent local mass matrices, and the StVK / tension-field membrane kernel (Eq FE-1..FE-4 of
// papers/fem_reference.md).
#include "fem_reference/membrane_fe.hpp"

#include "mechanics/parallel.hpp"
#include "mechanics/tension_field.hpp"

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

#include <Eigen/Dense>

#include <algorithm>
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

}  // namespace

struct MembraneFE::Impl {
  // Per-cell constants of the reference configuration.
  struct Cell {
    std::array<int, 3> nodes;            // mesh nodes = deal.II vertices 0, 1, 2 of the cell
    std::array<std::array<double, 2>, 3> g;  // 2D gradient of N_a in the frame (e1, e2) [1/m]
    double volume = 0;                   // A t [m^3]
    double area = 0;                     // A [m^2]
    int part = 0;                        // index into the model's parts (its material)
    geometry::Vec3 e1, e2;               // reference frame (e1 along edge 0)
    std::array<geometry::Vec3, 3> X;     // reference positions of the vertices [m]
  };

  dealii::Triangulation<dim, spacedim> tria;
  dealii::FESystem<dim, spacedim> fe{dealii::FE_SimplexP<dim, spacedim>(1), spacedim};
  dealii::DoFHandler<dim, spacedim> dof_handler;
  std::vector<int> dof_to_flat;  // global DoF -> 3*node + component
  std::vector<Cell> cells;
  mechanics::ScatterSchedule schedule;  // coloured cell blocks (mechanics/parallel.hpp)
  std::vector<double> masses;
  mechanics::MembraneModel model;
  std::vector<mechanics::PlaneStress> d;  // per part
  std::vector<double> youngs;             // per part: E [Pa] (the wrinkled uniaxial stress)
  mechanics::Wrinkling wrinkling = mechanics::Wrinkling::none;
  double dt_bound = 0;
  int n_nodes = 0;

  // F (3x2, column J = sum_a x_a g_aJ) and the Voigt Green strain e = (E11, E22, 2 E12), in
  // displacement form F = F0 + H, H = sum_a (x_a - X_a) g_a, F0 = [e1 e2]:
  //   2 E = F0^T H + H^T F0 + H^T H
  // which avoids the cancellation of F^T F - I (relative round-off eps / strain, 1e-11 at the
  // strains of the Hencky cases, would otherwise floor Newton's residual).
  static void kinematics(const Cell& c, const double* x, double F[3][2], double e[3]) {
    double H[3][2] = {{0, 0}, {0, 0}, {0, 0}};
    for (int a = 0; a < 3; ++a) {
      const double* xa = x + 3 * c.nodes[a];
      for (int i = 0; i < 3; ++i) {
        const double u = xa[i] - c.X[a][i];
        H[i][0] += u * c.g[a][0];
        H[i][1] += u * c.g[a][1];
      }
    }
    double h00 = 0, h11 = 0, h01 = 0, a0 = 0, a1 = 0, b01 = 0, b10 = 0;
    for (int i = 0; i < 3; ++i) {
      F[i][0] = c.e1[i] + H[i][0];
      F[i][1] = c.e2[i] + H[i][1];
      h00 += H[i][0] * H[i][0];
      h11 += H[i][1] * H[i][1];
      h01 += H[i][0] * H[i][1];
      a0 += c.e1[i] * H[i][0];
      a1 += c.e2[i] * H[i][1];
      b01 += c.e1[i] * H[i][1];
      b10 += c.e2[i] * H[i][0];
    }
    e[0] = a0 + 0.5 * h00;
    e[1] = a1 + 0.5 * h11;
    e[2] = b01 + b10 + h01;
  }

  // S (S11, S22, S12) [Pa] and energy density w [J/m^3] of the chosen law at e.
  mechanics::WrinkleState stress(int part, const double e[3], double S[3], double* w) const {
    const mechanics::PlaneStress& dp = d[part];
    if (wrinkling == mechanics::Wrinkling::tension_field)
      return mechanics::tension_field_stress(e, dp, youngs[part], S, w);
    S[0] = dp.d11 * e[0] + dp.d12 * e[1];
    S[1] = dp.d12 * e[0] + dp.d11 * e[1];
    S[2] = dp.d33 * e[2];
    if (w) *w = 0.5 * (S[0] * e[0] + S[1] * e[1] + S[2] * e[2]);
    return mechanics::WrinkleState::taut;
  }

  // Material tangent C = dS/de (3x3 Voigt, engineering shear) at e.
  void material_tangent(int part, const double e[3], double C[3][3]) const {
    if (wrinkling == mechanics::Wrinkling::none) {
      const mechanics::PlaneStress& dp = d[part];
      const double D[3][3] = {{dp.d11, dp.d12, 0}, {dp.d12, dp.d11, 0}, {0, 0, dp.d33}};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) C[i][j] = D[i][j];
      return;
    }
    // Central differences of the (degree-1 homogeneous, piecewise smooth) tension-field law.
    const double scale = std::max({std::abs(e[0]), std::abs(e[1]), std::abs(e[2]), 1e-12});
    const double h = 1e-6 * scale;
    for (int j = 0; j < 3; ++j) {
      double ep[3] = {e[0], e[1], e[2]}, em[3] = {e[0], e[1], e[2]}, sp[3], sm[3];
      ep[j] += h;
      em[j] -= h;
      stress(part, ep, sp, nullptr);
      stress(part, em, sm, nullptr);
      for (int i = 0; i < 3; ++i) C[i][j] = (sp[i] - sm[i]) / (2 * h);
    }
  }
};

namespace {
mechanics::MembraneModel one_material(const mechanics::Material& m, mechanics::Wrinkling wrinkling) {
  mechanics::MembraneModel model;
  model.material = m;
  model.wrinkling = wrinkling;
  return model;
}
}  // namespace

MembraneFE::MembraneFE(const geometry::Mesh& mesh, const mechanics::Material& m, mechanics::Wrinkling wrinkling)
    : MembraneFE(mesh, one_material(m, wrinkling)) {}

MembraneFE::MembraneFE(const geometry::Mesh& mesh, const mechanics::MembraneModel& model)
    : impl_(std::make_unique<Impl>()) {
  mechanics::validate(model, mesh.num_triangles());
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
  // Nodes used by no triangle may follow every used one (the cable nodes a model adds,
  // apps/model.hpp): they are in x, f and the masses (0 here) but not in the triangulation.
  int n_used = n;
  while (n_used > 0 && !used[n_used - 1]) --n_used;
  for (int i = 0; i < n_used; ++i)
    if (!used[i])
      throw std::invalid_argument("MembraneFE: node " + std::to_string(i) +
                                  " is used by no triangle (only nodes after every used one may be)");
  d.n_nodes = n;
  d.model = model;
  for (int k = 0; k < model.num_parts(); ++k) {
    d.d.push_back(mechanics::plane_stress(model.part_material(k)));
    d.youngs.push_back(model.part_material(k).youngs_modulus);
  }
  d.wrinkling = model.wrinkling;

  try {
    std::vector<dealii::Point<spacedim>> vertices(n_used);
    for (int i = 0; i < n_used; ++i)
      vertices[i] = dealii::Point<spacedim>(mesh.positions[i][0], mesh.positions[i][1],
                                            mesh.positions[i][2]);
    std::vector<dealii::CellData<dim>> cell_data(mesh.num_triangles(), dealii::CellData<dim>(3));
    for (int t = 0; t < mesh.num_triangles(); ++t)
      for (int k = 0; k < 3; ++k) cell_data[t].vertices[k] = mesh.triangles[t][k];
    d.tria.create_triangulation(vertices, cell_data, dealii::SubCellData());

    d.dof_handler.reinit(d.tria);
    d.dof_handler.distribute_dofs(d.fe);
    const unsigned n_local = d.fe.n_dofs_per_cell();
    std::vector<int> local_component(n_local), local_vertex(n_local);
    for (unsigned i = 0; i < n_local; ++i) {
      const auto ci = d.fe.system_to_component_index(i);
      local_component[i] = static_cast<int>(ci.first);
      local_vertex[i] = static_cast<int>(ci.second);  // FE_SimplexP(1): shape a = vertex a
    }

    const dealii::MappingFE<dim, spacedim> mapping(dealii::FE_SimplexP<dim, spacedim>(1));
    const dealii::QGaussSimplex<dim> quadrature(1);
    dealii::FEValues<dim, spacedim> fe_values(
        mapping, d.fe, quadrature,
        dealii::update_gradients | dealii::update_JxW_values | dealii::update_normal_vectors);
    // Mass: the consistent P1 mass is quadratic, QGaussSimplex(2) (3 points) integrates it exactly.
    const dealii::QGaussSimplex<dim> mass_quadrature(2);
    dealii::FEValues<dim, spacedim> fe_mass(mapping, d.fe, mass_quadrature,
                                            dealii::update_values | dealii::update_JxW_values);
    // Every cell's own geometry, whatever deal.II's thread count: FEValues::reinit reuses the
    // previous cell's mapping data (Jacobians, JxW, gradients) when a cell is a translation of it
    // to within 1e-12 of the distance between them (CellSimilarity::translation; deal.II 9.4
    // checks this only while it runs on one thread, MultithreadInfo::n_threads() == 1). The
    // renumbered meshes put near-translations side by side (the rings of a structured tube), and
    // the lumped masses of the two-part cylinder (tests/solvers) then differed by up to 3.4e-13,
    // at 53 of its 226 nodes, between the serial `inflate` (threaded deal.II) and
    // `inflate_fem_mpi` (one thread per rank) or `DEAL_II_NUM_THREADS=1 inflate`. A reinit on a cell of another triangulation in between invalidates the previous
    // cell (FEValues compares only cells of one triangulation), so nothing is reused.
    dealii::Triangulation<dim, spacedim> other;
    {
      const std::vector<dealii::Point<spacedim>> v = {dealii::Point<spacedim>(0, 0, 0), dealii::Point<spacedim>(1, 0, 0),
                                                      dealii::Point<spacedim>(0, 1, 0)};
      std::vector<dealii::CellData<dim>> one(1, dealii::CellData<dim>(3));
      one[0].vertices = {0, 1, 2};
      other.create_triangulation(v, one, dealii::SubCellData());
    }
    const auto reinit_alone = [&](dealii::FEValues<dim, spacedim>& values, const auto& cell) {
      values.reinit(other.begin_active());
      values.reinit(cell);
      if (values.get_cell_similarity() != dealii::CellSimilarity::none)
        throw std::logic_error("MembraneFE: deal.II reused another cell's geometry");
    };
    d.masses.assign(n, 0.0);
    d.dof_to_flat.assign(d.dof_handler.n_dofs(), -1);
    d.cells.resize(d.tria.n_active_cells());
    std::vector<dealii::types::global_dof_index> dofs(n_local);
    for (const auto& cell : d.dof_handler.active_cell_iterators()) {
      const unsigned c = cell->active_cell_index();
      for (unsigned k = 0; k < 3; ++k)
        if (static_cast<int>(cell->vertex_index(k)) != mesh.triangles[c][k])
          throw std::runtime_error("deal.II cell " + std::to_string(c) + " vertex " +
                                   std::to_string(k) + " is not the triangle's node");
      reinit_alone(fe_values, cell);
      reinit_alone(fe_mass, cell);
      cell->get_dof_indices(dofs);
      Impl::Cell& cd = d.cells[c];
      cd.nodes = mesh.triangles[c];
      cd.part = model.part_of(static_cast<int>(c));
      const mechanics::Material& m = model.part_material(cd.part);
      const double rho_t = m.density * m.thickness;
      for (int a = 0; a < 3; ++a) cd.X[a] = mesh.positions[cd.nodes[a]];
      const geometry::Vec3 X0 = mesh.positions[cd.nodes[0]], X1 = mesh.positions[cd.nodes[1]];
      const dealii::Tensor<1, spacedim> nrm = fe_values.normal_vector(0);
      cd.e1 = (X1 - X0).normalized();
      cd.e2 = geometry::Vec3(nrm[0], nrm[1], nrm[2]).cross(cd.e1).normalized();
      for (unsigned i = 0; i < n_local; ++i) {
        const int flat = 3 * mesh.triangles[c][local_vertex[i]] + local_component[i];
        int& map = d.dof_to_flat[dofs[i]];
        if (map >= 0 && map != flat)
          throw std::runtime_error("DoF " + std::to_string(dofs[i]) + " maps to two nodes");
        map = flat;
        if (local_component[i] != 0) continue;
        // the gradient of the vector shape function i in its nonzero component is grad N_a
        const dealii::Tensor<1, spacedim> g = fe_values.shape_grad_component(i, 0, 0);
        const int a = local_vertex[i];
        cd.g[a][0] = g[0] * cd.e1.x() + g[1] * cd.e1.y() + g[2] * cd.e1.z();
        cd.g[a][1] = g[0] * cd.e2.x() + g[1] * cd.e2.y() + g[2] * cd.e2.z();
        // Row i of the consistent local mass matrix (only DoFs of the same component couple).
        double row = 0;
        for (unsigned j = 0; j < n_local; ++j) {
          if (local_component[j] != 0) continue;
          for (unsigned q = 0; q < mass_quadrature.size(); ++q)
            row += rho_t * fe_mass.shape_value(i, q) * fe_mass.shape_value(j, q) * fe_mass.JxW(q);
        }
        d.masses[mesh.triangles[c][a]] += row;
      }
      const double area = fe_values.JxW(0);
      if (!(area > 0))
        throw std::invalid_argument("MembraneFE: triangle " + std::to_string(c) +
                                    " is degenerate");
      cd.area = area;
      cd.volume = area * m.thickness;
    }
    for (std::size_t g = 0; g < d.dof_to_flat.size(); ++g)
      if (d.dof_to_flat[g] < 0) throw std::runtime_error("DoF " + std::to_string(g) + " unmapped");
  } catch (const dealii::ExceptionBase& e) {
    throw std::runtime_error(std::string("MembraneFE: deal.II rejected the mesh: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("MembraneFE: ") + e.what());
  }

  // Element eigenvalue bound: in-plane 6x6 stiffness V B^T D B at the reference (F = I in the
  // element frame) against the element's share rho t A / 3 of the row-sum mass of each vertex.
  double omega2_max = 0;
  for (const Impl::Cell& c : d.cells) {
    const mechanics::PlaneStress& dp = d.d[c.part];
    const double D[3][3] = {{dp.d11, dp.d12, 0}, {dp.d12, dp.d11, 0}, {0, 0, dp.d33}};
    Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
    for (int a = 0; a < 3; ++a) {
      B(0, 2 * a) = c.g[a][0];
      B(1, 2 * a + 1) = c.g[a][1];
      B(2, 2 * a) = c.g[a][1];
      B(2, 2 * a + 1) = c.g[a][0];
    }
    Eigen::Matrix3d Dm;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Dm(i, j) = D[i][j];
    const Eigen::Matrix<double, 6, 6> K = c.volume * B.transpose() * Dm * B;
    const double m_share = model.part_material(c.part).density * c.volume / 3;
    const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(K, Eigen::EigenvaluesOnly)
                            .eigenvalues()
                            .maxCoeff();
    omega2_max = std::max(omega2_max, lmax / m_share);
  }
  d.dt_bound = 2.0 / std::sqrt(omega2_max);
  d.schedule = mechanics::make_scatter_schedule(mesh.triangles);
}

MembraneFE::~MembraneFE() = default;
MembraneFE::MembraneFE(MembraneFE&&) noexcept = default;
MembraneFE& MembraneFE::operator=(MembraneFE&&) noexcept = default;

// Over the coloured cell blocks: threads, and the same sums for any thread count.
void MembraneFE::add_internal_forces(const double* x, double* f) const {
  const Impl& d = *impl_;
  const Impl::Cell* cells = d.cells.data();
  d.schedule.run([&](int begin, int end) {
  double F[3][2], e[3], S[3];
  for (int ci = begin; ci < end; ++ci) {
    const Impl::Cell& c = cells[ci];
    Impl::kinematics(c, x, F, e);
    d.stress(c.part, e, S, nullptr);
    // P = F S (3x2), f_a = -V P g_a (Eq FE-3)
    double P[3][2];
    for (int i = 0; i < 3; ++i) {
      P[i][0] = F[i][0] * S[0] + F[i][1] * S[2];
      P[i][1] = F[i][0] * S[2] + F[i][1] * S[1];
    }
    for (int a = 0; a < 3; ++a) {
      double* fa = f + 3 * c.nodes[a];
      for (int i = 0; i < 3; ++i) fa[i] -= c.volume * (P[i][0] * c.g[a][0] + P[i][1] * c.g[a][1]);
    }
  }
  });
}

double MembraneFE::strain_energy(const double* x) const {
  const Impl& d = *impl_;
  const Impl::Cell* cells = d.cells.data();
  return mechanics::blocked_sum<double>(static_cast<long>(d.cells.size()), mechanics::kBlock, [&](long b, long end) {
    double F[3][2], e[3], S[3], w_cell;
    double w = 0;
    for (long ci = b; ci < end; ++ci) {
      const Impl::Cell& c = cells[ci];
      Impl::kinematics(c, x, F, e);
      d.stress(c.part, e, S, &w_cell);
      w += c.volume * w_cell;
    }
    return w;
  });
}

void MembraneFE::element_tangents(const double* x, const ElementMatrixSink& sink, double slack_fraction) const {
  const Impl& d = *impl_;
  double F[3][2], e[3], S[3], C[3][3], K[81];
  for (const Impl::Cell& c : d.cells) {
    Impl::kinematics(c, x, F, e);
    const mechanics::WrinkleState state = d.stress(c.part, e, S, nullptr);
    d.material_tangent(c.part, e, C);
    if (slack_fraction > 0 && state != mechanics::WrinkleState::taut) {
      const mechanics::PlaneStress& dp = d.d[c.part];
      C[0][0] += slack_fraction * dp.d11;
      C[1][1] += slack_fraction * dp.d11;
      C[0][1] += slack_fraction * dp.d12;
      C[1][0] += slack_fraction * dp.d12;
      C[2][2] += slack_fraction * dp.d33;
    }
    // B_a (3 Voigt rows x 3 components): de = sum_a B_a dx_a (Eq FE-4)
    double B[3][3][3];
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 3; ++i) {
        B[a][0][i] = c.g[a][0] * F[i][0];
        B[a][1][i] = c.g[a][1] * F[i][1];
        B[a][2][i] = c.g[a][0] * F[i][1] + c.g[a][1] * F[i][0];
      }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        // geometric part g_a . S g_b
        const double geo = c.g[a][0] * (S[0] * c.g[b][0] + S[2] * c.g[b][1]) +
                           c.g[a][1] * (S[2] * c.g[b][0] + S[1] * c.g[b][1]);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            double mat = 0;
            for (int r = 0; r < 3; ++r)
              for (int s = 0; s < 3; ++s) mat += B[a][r][i] * C[r][s] * B[b][s][j];
            K[(3 * a + i) * 9 + 3 * b + j] = c.volume * (mat + (i == j ? geo : 0.0));
          }
      }
    sink(c.nodes, K);
  }
}

void MembraneFE::isotropic_tension_tangents(double N0, const ElementMatrixSink& sink) const {
  double K[81];
  for (const Impl::Cell& c : impl_->cells) {
    const double area = c.area;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double gg = c.g[a][0] * c.g[b][0] + c.g[a][1] * c.g[b][1];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) K[(3 * a + i) * 9 + 3 * b + j] = i == j ? area * N0 * gg : 0.0;
      }
    sink(c.nodes, K);
  }
}

std::array<double, 3> MembraneFE::element_stress(const double* x, int cell, int* state) const {
  const Impl& d = *impl_;
  double F[3][2], e[3];
  std::array<double, 3> S{};
  const Impl::Cell& c = d.cells.at(cell);
  Impl::kinematics(c, x, F, e);
  const mechanics::WrinkleState s = d.stress(c.part, e, S.data(), nullptr);
  if (state) *state = static_cast<int>(s);
  return S;
}

std::array<double, 3> MembraneFE::element_strain(const double* x, int cell) const {
  double F[3][2];
  std::array<double, 3> e{};
  Impl::kinematics(impl_->cells.at(cell), x, F, e.data());
  return e;
}

std::array<geometry::Vec3, 2> MembraneFE::element_frame(int cell) const {
  const Impl::Cell& c = impl_->cells.at(cell);
  return {c.e1, c.e2};
}

const std::vector<double>& MembraneFE::lumped_masses() const { return impl_->masses; }
double MembraneFE::stable_time_step() const { return impl_->dt_bound; }
mechanics::Wrinkling MembraneFE::wrinkling() const { return impl_->wrinkling; }
const mechanics::Material& MembraneFE::material() const { return impl_->model.part_material(0); }
const mechanics::MembraneModel& MembraneFE::model() const { return impl_->model; }
int MembraneFE::num_nodes() const { return impl_->n_nodes; }
int MembraneFE::num_cells() const { return static_cast<int>(impl_->cells.size()); }
const std::vector<int>& MembraneFE::dof_to_flat_index() const { return impl_->dof_to_flat; }

}  // namespace fem_reference
