// #22: 3D midpoint subdivision clipping with 6-bit end codes, against the box and against the
// truncated pyramid of vision.
#pragma once

#include "hsr/Clip3dTypes.h"

namespace sightline {

// A piece whose end codes accept (both 0) or reject (common bit) it trivially is decided; any
// other piece is halved until it is shorter than `epsilon` (> 0, else std::invalid_argument).
// The visible ends are within `epsilon` of the exact ones; a visible part shorter than about
// epsilon may be lost. The volume must be valid() (else: not visible); no heap allocation.
Clip3dResult clipMidpoint3d(const ClipBox3d& box, const Segment3d& segment, double epsilon);
Clip3dResult clipMidpoint3d(const ViewPyramid3d& pyramid, const Segment3d& segment, double epsilon);

} // namespace sightline
