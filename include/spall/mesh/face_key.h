#ifndef spall_mesh_face_key_h
#define spall_mesh_face_key_h

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace Spall
{
  namespace Mesh
  {
    /**
     * The name of a mesh face independent of the cell that lists it and of
     * the order in which it lists the nodes: the node indices of the face,
     * sorted ascending; unused entries (a triangle or an edge) hold the
     * maximum unsigned int. Two cells share a face exactly if their keys of
     * it are equal, which is how the mesh reader, the triangulation and the
     * particle generator find shared and boundary faces.
     */
    using FaceKey = std::array<unsigned int, 4>;

    /**
     * The FaceKey of the face with the @p n node indices @p nodes (in any
     * order; at most four are read).
     */
    inline FaceKey
    make_key(const unsigned int *nodes, const unsigned int n)
    {
      FaceKey key;
      key.fill(std::numeric_limits<unsigned int>::max());
      for (unsigned int i = 0; i < n && i < 4; ++i) // insertion sort
        {
          unsigned int j = i;
          for (; j > 0 && key[j - 1] > nodes[i]; --j)
            key[j] = key[j - 1];
          key[j] = nodes[i];
        }
      return key;
    }

    /** Hash of a FaceKey, so that it can key an std::unordered_map. */
    struct FaceKeyHash
    {
      std::size_t
      operator()(const FaceKey &key) const
      {
        // splitmix64 finaliser of the four indices packed in two words.
        const auto mix = [](std::uint64_t z) {
          z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
          z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
          return z ^ (z >> 31);
        };
        const std::uint64_t a = (std::uint64_t(key[0]) << 32) | key[1];
        const std::uint64_t b = (std::uint64_t(key[2]) << 32) | key[3];
        return mix(a ^ mix(b));
      }
    };
  } // namespace Mesh
} // namespace Spall

#endif
