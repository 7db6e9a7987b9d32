#ifndef spall_base_config_h
#define spall_base_config_h

/**
 * @file
 * Project-wide definitions: the namespace, and the macro that instantiates
 * dimension templates for 2 and 3 (as ASPECT's ASPECT_INSTANTIATE).
 */

/**
 * Instantiate the macro argument @p INSTANTIATIONS for dim = 2 and 3. Each
 * templated source file ends with one such block.
 */
#define SPALL_INSTANTIATE(INSTANTIATIONS) \
  INSTANTIATIONS(2)                       \
  INSTANTIATIONS(3)

namespace Spall
{
  /** Index of a particle, a degree of freedom owner, within one subdomain. */
  using index_type = unsigned int;
} // namespace Spall

#endif
