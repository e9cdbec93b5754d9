"""mcrt: the study runner. Config -> jobs -> executor -> store -> report, in that direction."""

# Released with the renderer: CMakeLists.txt's project() VERSION is the same number.
__version__ = "0.2.0"
