// EFG::Subdomain<dim>: the particles' state in a checkpoint.
#include <spall/checkpoint/archive.h>
#include <spall/efg/subdomain.h>

namespace Spall
{
  namespace EFG
  {
    template <int dim>
    void
    Subdomain<dim>::checkpoint(Checkpoint::Archive &archive)
    {
      archive.section("particles");
      std::uint64_t n = n_particles();
      archive.expect(n, "another number of particles");
      archive.expect(n_state, "another number of material state variables");
      // Rows change only with fracture and re-basing; otherwise setup()
      // has built them as they are (a third of an elastic checkpoint).
      bool rows_change = fracture_enabled || parameters.rebasing;
      archive.expect(rows_change,
                     "fracture or re-basing is on in one run only");
      if (rows_change)
        archive(gradient.start, gradient.node, gradient.coefficient, value);
      archive(F, P, state, previous_displacement, released);
      archive(displacement_offset, base_inverse, rebased, rebased_row_count);
      archive(rebasing_count, flagged, rebasing_due);
      if (!archive.loading())
        return;
      if (gradient.start.size() != n + 1 ||
          gradient.node.size() != gradient.start.back() ||
          gradient.coefficient.size() != gradient.node.size() ||
          value.size() != gradient.node.size() || F.size() != n ||
          P.size() != n || state.size() != n * n_state)
        throw Checkpoint::Error("the particles' arrays are inconsistent");
      // The thread blocks' touched ranges follow the rows' patterns.
      if (rows_change)
        partition_into_blocks();
    }



    // The members defined here (the class itself is instantiated in
    // subdomain.cc, with the members defined there).
#define INSTANTIATE(dim) \
  template void Subdomain<dim>::checkpoint(Checkpoint::Archive &);
    SPALL_INSTANTIATE(INSTANTIATE)
#undef INSTANTIATE
  } // namespace EFG
} // namespace Spall
