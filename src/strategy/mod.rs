//! Team play: situation, SBSP formation targets, DPRE roles, the active
//! player's behaviour. Sees the world, commands skills; never sees joints.
