"""The SUMO stage: the only package that talks to libsumo (and reads SUMO's files)."""
