#ifndef spall_model_probes_h
#define spall_model_probes_h

#include <deal.II/base/point.h>

#include <spall/model/model.h>

#include <string>
#include <utility>
#include <vector>

namespace Spall
{
  /**
   * Points of a model where displacement, velocity and stress are read
   * every statistics interval (Output/Probe points): inside the FE mesh
   * from the cell's shape functions and the cell's mean stress, elsewhere
   * from the MLS interpolant of the particles (and of their stresses).
   */
  template <int dim>
  class Probes
  {
  public:
    /**
     * Probes of @p model at @p points; throws InputError
     * ("Output/Probe points") if one lies outside the body, or on several
     * MPI ranks.
     */
    Probes(const Model<dim>                      &model,
           const std::vector<dealii::Point<dim>> &points);

    /** Number of probe points. */
    unsigned int
    size() const
    {
      return probes.size();
    }

    /**
     * What probe @p p reads: "FE" (inside the FE mesh, the overlap band
     * included) or "particles".
     */
    std::string
    reads(const unsigned int p) const
    {
      return probes[p].cell >= 0 ? "FE" : "particles";
    }

    /**
     * u, v (dim components each) and the Cauchy stress (xx, yy, zz, xy, yz,
     * xz) of each probe, probe after probe. Units: m, m/s, Pa.
     */
    std::vector<double> values() const;

  private:
    const Model<dim> &model;

    struct Probe
    {
      /** Row over the nodes (FE or particle nodes, model indices). */
      std::vector<std::pair<unsigned int, double>> row;
      /** FE cell for the stress, or -1 (then from the particles). */
      int cell = -1;
    };
    std::vector<Probe> probes;
  };
} // namespace Spall

#endif
