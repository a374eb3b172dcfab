# plugin/: the MeshLab 2020.09 filter plugin.
