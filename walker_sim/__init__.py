"""Seven-link passivity-based walker: dynamics, contacts, impacts and the simulator node."""
