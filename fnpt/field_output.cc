#include "fnpt/field_output.h"

#include "fnpt/wave_tank_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <stdexcept>
#include <string>

namespace hyflume::fnpt {

using namespace dealii;

namespace {

/// From (phi, phi_t) on the mapped cells: velocity grad phi and the Bernoulli pressure
/// p = -rho (phi_t + |grad phi|^2/2 + g z + a_T x) (the last term in a moving tank's frame).
class VelocityPressure : public DataPostprocessor<2>
{
public:
  VelocityPressure(double rho, double g, double a_tank) : rho_(rho), g_(g), a_(a_tank) {}

  void evaluate_vector_field(const DataPostprocessorInputs::Vector<2> &in,
                             std::vector<Vector<double>> &out) const override
  {
    for (std::size_t q = 0; q < in.solution_values.size(); ++q)
      {
        const Tensor<1, 2> &grad = in.solution_gradients[q][0];
        const Point<2> &p = in.evaluation_points[q];
        out[q][0] = in.solution_values[q][0];
        out[q][1] = in.solution_values[q][1];
        out[q][2] = grad[0];
        out[q][3] = grad[1];
        out[q][4] = -rho_ * (in.solution_values[q][1] + 0.5 * grad.norm_square() + g_ * p[1] + a_ * p[0]);
      }
  }
  std::vector<std::string> get_names() const override { return {"phi", "phi_t", "velocity", "velocity", "pressure"}; }
  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  get_data_component_interpretation() const override
  {
    using DCI = DataComponentInterpretation::DataComponentInterpretation;
    return {DCI::component_is_scalar, DCI::component_is_scalar, DCI::component_is_part_of_vector,
            DCI::component_is_part_of_vector, DCI::component_is_scalar};
  }
  UpdateFlags get_needed_update_flags() const override
  {
    return update_values | update_gradients | update_quadrature_points;
  }

private:
  double rho_, g_, a_;
};

} // namespace

FieldSnapshot field_snapshot(const NumericalWaveTank &tank)
{
  const auto frame = tank.capture_frame();
  const auto &d = tank.impl();
  const FlumeMesh &mesh = d.mesh;
  // (phi, phi_t) as the two components of a vector field on the displacement's DoFHandler.
  Vector<double> both(mesh.displacement_dof_handler().n_dofs());
  {
    const auto &fe = mesh.displacement_fe();
    std::vector<types::global_dof_index> local(fe.n_dofs_per_cell()), scalar(mesh.fe().n_dofs_per_cell());
    auto cs = mesh.dof_handler().begin_active();
    for (auto cell = mesh.displacement_dof_handler().begin_active(); cell != mesh.displacement_dof_handler().end();
         ++cell, ++cs)
      {
        if (!cell->is_locally_owned()) continue;
        cell->get_dof_indices(local);
        cs->get_dof_indices(scalar);
        for (unsigned int k = 0; k < fe.n_dofs_per_cell(); ++k)
          {
            const auto ci = fe.system_to_component_index(k);
            both[local[k]] = ci.first == 0 ? frame->phi[scalar[ci.second]] : frame->phi_t[scalar[ci.second]];
          }
      }
  }
  // The mapping reflects the last evaluation, which capture_frame() made the current state.
  VelocityPressure post(d.cfg.density, d.cfg.gravity, frame->tank_acceleration);
  DataOut<2> out;
  out.attach_dof_handler(mesh.displacement_dof_handler());
  out.add_data_vector(both, post);
  out.build_patches(mesh.mapping(), mesh.degree(), DataOut<2>::curved_inner_cells);
  DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(true, true));
  out.write_filtered_data(filter);

  FieldSnapshot f;
  f.time = frame->time;
  filter.fill_node_data(f.nodes);
  std::vector<unsigned int> cells;
  filter.fill_cell_data(0, cells);
  f.cells.assign(cells.begin(), cells.end());
  const std::size_t n_nodes = filter.n_nodes();
  for (unsigned int i = 0; i < filter.n_data_sets(); ++i)
    {
      const std::string name = filter.get_data_set_name(i);
      std::vector<double> &to = name == "phi" ? f.phi : name == "phi_t" ? f.phi_t : name == "velocity" ? f.velocity : f.pressure;
      to.assign(filter.get_data_set(i), filter.get_data_set(i) + n_nodes * filter.get_data_set_dim(i));
    }
  if (mesh.distributed())
    {
      // Each rank built the patches of its own cells: rank 0 gathers them into one snapshot (the
      // nodes on the partition boundaries appear once per rank; ParaView does not mind).
      const auto all_nodes = Utilities::MPI::gather(MPI_COMM_WORLD, f.nodes);
      const auto all_cells = Utilities::MPI::gather(MPI_COMM_WORLD, f.cells);
      std::vector<double> *sets[] = {&f.phi, &f.phi_t, &f.velocity, &f.pressure};
      std::vector<std::vector<std::vector<double>>> all_sets;
      for (const auto *set : sets) all_sets.push_back(Utilities::MPI::gather(MPI_COMM_WORLD, *set));
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
        {
          f.complete = false;
          return f;
        }
      f.nodes.clear();
      f.cells.clear();
      for (auto *set : sets) set->clear();
      for (std::size_t r = 0; r < all_nodes.size(); ++r)
        {
          const auto offset = static_cast<std::uint32_t>(f.nodes.size() / 2);
          f.nodes.insert(f.nodes.end(), all_nodes[r].begin(), all_nodes[r].end());
          for (const std::uint32_t v : all_cells[r]) f.cells.push_back(v + offset);
          for (std::size_t i = 0; i < 4; ++i) sets[i]->insert(sets[i]->end(), all_sets[i][r].begin(), all_sets[i][r].end());
        }
    }
  if (f.phi.size() != f.n_nodes() || f.phi_t.size() != f.n_nodes() || f.velocity.size() != 3 * f.n_nodes() ||
      f.pressure.size() != f.n_nodes())
    throw std::logic_error("field snapshot: the data sets of DataOut are not phi, phi_t, velocity (3), pressure");
  return f;
}

} // namespace hyflume::fnpt
