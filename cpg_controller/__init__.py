"""CPG controller: twelve unit oscillators driving joint equilibria and stiffnesses."""
