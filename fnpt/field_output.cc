#include "fnpt/field_output.h"

#include "fnpt/wave_tank_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hyflume::fnpt {

using namespace dealii;
namespace fs = std::filesystem;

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

void write_dataset(hid_t file, const std::string &name, hid_t type, const void *data, hsize_t rows, hsize_t cols)
{
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t set = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool written = set >= 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (!written) throw std::runtime_error("HDF5 cannot write the dataset " + name);
}

} // namespace

FieldWriter::FieldWriter(const std::string &directory) : dir_(directory)
{
  fs::create_directories(fs::path(dir_) / "snapshots");
}

void FieldWriter::write(const NumericalWaveTank &tank)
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

  std::vector<double> nodes;
  filter.fill_node_data(nodes);
  std::vector<unsigned int> cells;
  filter.fill_cell_data(0, cells);
  std::size_t n_nodes = filter.n_nodes(), n_cells = filter.n_cells();
  std::vector<std::vector<double>> sets(filter.n_data_sets());
  for (unsigned int i = 0; i < filter.n_data_sets(); ++i)
    sets[i].assign(filter.get_data_set(i), filter.get_data_set(i) + n_nodes * filter.get_data_set_dim(i));
  if (mesh.distributed())
    {
      // Each rank built the patches of its own cells: rank 0 gathers them into one snapshot (the
      // nodes on the partition boundaries appear once per rank; ParaView does not mind).
      const auto all_nodes = Utilities::MPI::gather(MPI_COMM_WORLD, nodes);
      const auto all_cells = Utilities::MPI::gather(MPI_COMM_WORLD, cells);
      std::vector<std::vector<std::vector<double>>> all_sets;
      for (const auto &set : sets) all_sets.push_back(Utilities::MPI::gather(MPI_COMM_WORLD, set));
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0) return;
      nodes.clear();
      cells.clear();
      for (auto &set : sets) set.clear();
      for (std::size_t r = 0; r < all_nodes.size(); ++r)
        {
          const auto offset = static_cast<unsigned int>(nodes.size() / 2);
          nodes.insert(nodes.end(), all_nodes[r].begin(), all_nodes[r].end());
          for (unsigned int v : all_cells[r]) cells.push_back(v + offset);
          for (std::size_t i = 0; i < sets.size(); ++i) sets[i].insert(sets[i].end(), all_sets[i][r].begin(), all_sets[i][r].end());
        }
      n_nodes = nodes.size() / 2;
      n_cells = cells.size() / 4;
    }

  char name[64];
  std::snprintf(name, sizeof name, "fnpt_%06zu.h5", entries_.size());
  const fs::path path = fs::path(dir_) / "snapshots" / name;
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("HDF5 cannot create " + path.string());
  // The file is closed however the writing ends: one left open by an error (a full disk) is
  // flushed again by the library at exit, which crashed.
  try
    {
      write_dataset(file, "nodes", H5T_NATIVE_DOUBLE, nodes.data(), n_nodes, 2);
      write_dataset(file, "cells", H5T_NATIVE_UINT, cells.data(), n_cells, 4);
      for (unsigned int i = 0; i < filter.n_data_sets(); ++i)
        write_dataset(file, filter.get_data_set_name(i), H5T_NATIVE_DOUBLE, sets[i].data(), n_nodes,
                      filter.get_data_set_dim(i));
      const hsize_t one = 1;
      const hid_t aspace = H5Screate_simple(1, &one, nullptr);
      const hid_t attr = H5Acreate2(file, "time", H5T_NATIVE_DOUBLE, aspace, H5P_DEFAULT, H5P_DEFAULT);
      const bool written = attr >= 0 && H5Awrite(attr, H5T_NATIVE_DOUBLE, &frame->time) >= 0;
      if (attr >= 0) H5Aclose(attr);
      H5Sclose(aspace);
      if (!written) throw std::runtime_error("HDF5 cannot write the time of " + path.string());
    }
  catch (...)
    {
      // The exception reports the failure: HDF5's own dump of the close is silenced meanwhile.
      H5E_auto2_t report = nullptr;
      void *data = nullptr;
      H5Eget_auto2(H5E_DEFAULT, &report, &data);
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      H5Fclose(file);
      H5Eset_auto2(H5E_DEFAULT, report, data);
      throw;
    }
  if (H5Fclose(file) < 0) throw std::runtime_error("HDF5 cannot finish " + path.string());
  entries_.push_back({frame->time, std::string("snapshots/") + name, n_nodes, n_cells});
  write_index();
}

void FieldWriter::continue_series(std::vector<Entry> kept)
{
  entries_ = std::move(kept);
  write_index();
}

void FieldWriter::write_index() const
{
  const fs::path target = fs::path(dir_) / index_name, tmp = fs::path(dir_) / "fields.xdmf.tmp";
  {
    std::ofstream x(tmp);
    x.precision(12);
    x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n  <Domain>\n"
      << "    <Grid Name=\"fnpt\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry &e : entries_)
      {
        const std::string N = std::to_string(e.nodes), C = std::to_string(e.cells);
        auto item = [&](const std::string &dims, const char *type, const std::string &set) {
          x << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type
            << "\" Precision=\"" << (std::string(type) == "UInt" ? 4 : 8) << "\" Format=\"HDF\">" << e.file << ":/" << set
            << "</DataItem>\n";
        };
        x << "      <Grid Name=\"mesh\" GridType=\"Uniform\">\n        <Time Value=\"" << e.time << "\"/>\n"
          << "        <Geometry GeometryType=\"XY\">\n";
        item(N + " 2", "Float", "nodes");
        x << "        </Geometry>\n        <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"" << C << "\">\n";
        item(C + " 4", "UInt", "cells");
        x << "        </Topology>\n";
        const std::pair<const char *, int> sets[] = {{"phi", 1}, {"phi_t", 1}, {"velocity", 3}, {"pressure", 1}};
        for (const auto &[set, dim] : sets)
          {
            x << "        <Attribute Name=\"" << set << "\" AttributeType=\"" << (dim == 1 ? "Scalar" : "Vector")
              << "\" Center=\"Node\">\n";
            item(N + " " + std::to_string(dim), "Float", set);
            x << "        </Attribute>\n";
          }
        x << "      </Grid>\n";
      }
    x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    x.close();
    if (!x)
      {
        // The index stays as it was (a full disk must not leave it empty).
        std::error_code ec;
        fs::remove(tmp, ec);
        throw std::runtime_error("cannot write " + tmp.string() + " (is the disk full?)");
      }
  }
  fs::rename(tmp, target);
}

} // namespace hyflume::fnpt
