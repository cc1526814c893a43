"""Level 5: exploring an unknown closed environment by virtual sectors (the paper's section 3.3)."""

from exmor.behaviours.explore.following import FollowWallLevel, LoopFollower, default_wall_follower
from exmor.behaviours.explore.level import ExploreLevel, ExplorePicture, ExploreSettings, Phase
from exmor.behaviours.explore.loop import LoopTracker, encloses
from exmor.behaviours.explore.sectors import SectorGrid, SectorPicture, SectorState

__all__ = ["ExploreLevel", "ExplorePicture", "ExploreSettings", "FollowWallLevel",
           "LoopFollower", "LoopTracker", "Phase", "SectorGrid", "SectorPicture",
           "SectorState", "default_wall_follower", "encloses"]
