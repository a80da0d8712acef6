# owned by the tiler work; see docs/tile-format.md
