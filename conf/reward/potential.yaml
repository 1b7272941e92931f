# Potential-based shaping (Ng et al. 1999): F = gamma Phi(s') - Phi(s), Phi = -|x - x_target| / width.
# Leaves the optimal policy unchanged; gamma follows the agent's.
terms: {potential: 1.0}
