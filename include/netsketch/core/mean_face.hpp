/// @file
/// ibug68_ict_neutral(): the 68 iBUG landmarks of ICT-FaceKit's generic neutral face in 3D, the
/// depth a 2D tracker's points do not have (Layout::mean_face, SourceAlignment's 3D head pose).
///
/// The vertices are the `generic_neutral_mesh` row of data/ict/ict_lm68.txt, in the model's own
/// axes and units (centimetres; x towards the subject's left, y up, z out of the face towards the
/// camera). tests/core/head_pose.cpp checks them against that file.
///
/// From ICT-FaceKit (github.com/ICT-VGL/ICT-FaceKit), under the MIT License:
///
///   Copyright (c) 2020 USC Institute for Creative Technologies
///
///   Permission is hereby granted, free of charge, to any person obtaining a copy of this
///   software and associated documentation files (the "Software"), to deal in the Software
///   without restriction, including without limitation the rights to use, copy, modify, merge,
///   publish, distribute, sublicense, and/or sell copies of the Software, and to permit persons
///   to whom the Software is furnished to do so, subject to the following conditions:
///
///   The above copyright notice and this permission notice shall be included in all copies or
///   substantial portions of the Software.
///
///   THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,
///   INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR
///   PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE
///   FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR
///   OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER
///   DEALINGS IN THE SOFTWARE.
#pragma once

#include <netsketch/config.hpp>

#include <array>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// The 68 vertices, iBUG 68's order, ICT-FaceKit's axes (see the file comment).
inline const std::array<std::array<double, 3>, 68>& ibug68_ict_neutral() noexcept {
  static constexpr std::array<std::array<double, 3>, 68> vertices{{
      {-7.36302, 3.67627, 3.65671},  // 0
      {-7.2762, 1.49107, 3.92502},  // 1
      {-6.93758, -0.461395, 4.53291},  // 2
      {-6.55667, -2.35635, 5.17383},  // 3
      {-5.72405, -4.48679, 6.12746},  // 4
      {-4.3023, -6.20722, 7.34718},  // 5
      {-3.05112, -6.91235, 8.771},  // 6
      {-1.53686, -7.25801, 10.2709},  // 7
      {0, -7.5671, 10.432},  // 8
      {1.53686, -7.25801, 10.2709},  // 9
      {3.05112, -6.91235, 8.771},  // 10
      {4.3023, -6.20722, 7.34718},  // 11
      {5.72405, -4.48679, 6.12746},  // 12
      {6.55667, -2.35635, 5.17383},  // 13
      {6.93758, -0.461395, 4.53291},  // 14
      {7.2762, 1.49107, 3.92502},  // 15
      {7.36302, 3.67627, 3.65671},  // 16
      {-5.81543, 5.19874, 7.91038},  // 17
      {-4.93265, 5.97679, 8.98888},  // 18
      {-3.79325, 6.25506, 9.82752},  // 19
      {-2.41454, 6.19166, 10.4817},  // 20
      {-1.17186, 5.90834, 10.7279},  // 21
      {1.17186, 5.90834, 10.7279},  // 22
      {2.41454, 6.19166, 10.4817},  // 23
      {3.79325, 6.25506, 9.82752},  // 24
      {4.93265, 5.97679, 8.98888},  // 25
      {5.81543, 5.19874, 7.91038},  // 26
      {0, 3.74104, 10.7344},  // 27
      {0, 2.63431, 11.5179},  // 28
      {0, 1.61155, 12.306},  // 29
      {0, 0.405942, 13.0691},  // 30
      {-1.25309, -1.14472, 10.8712},  // 31
      {-0.602438, -1.13765, 11.4192},  // 32
      {0, -1.20332, 11.5657},  // 33
      {0.602438, -1.13765, 11.4192},  // 34
      {1.25309, -1.14472, 10.8712},  // 35
      {-4.45898, 3.4321, 8.60292},  // 36
      {-3.86913, 3.87473, 9.36266},  // 37
      {-2.78133, 3.93608, 9.53141},  // 38
      {-1.84379, 3.25192, 9.19574},  // 39
      {-2.72923, 3.08473, 9.41395},  // 40
      {-3.85603, 3.07165, 9.22872},  // 41
      {1.84411, 3.25239, 9.19552},  // 42
      {2.78133, 3.93608, 9.53141},  // 43
      {3.86913, 3.87473, 9.36266},  // 44
      {4.45898, 3.4321, 8.60292},  // 45
      {3.85603, 3.07165, 9.22872},  // 46
      {2.72923, 3.08473, 9.41395},  // 47
      {-2.53489, -3.51957, 10.1875},  // 48
      {-1.70206, -2.77681, 11.221},  // 49
      {-0.72822, -2.4223, 11.7294},  // 50
      {0, -2.48251, 11.8387},  // 51
      {0.72822, -2.4223, 11.7294},  // 52
      {1.70206, -2.77681, 11.221},  // 53
      {2.53489, -3.51957, 10.1875},  // 54
      {1.80084, -4.0565, 10.8984},  // 55
      {1.03429, -4.30231, 11.3885},  // 56
      {0, -4.37695, 11.5492},  // 57
      {-1.03429, -4.30231, 11.3885},  // 58
      {-1.80084, -4.0565, 10.8984},  // 59
      {-2.20919, -3.49007, 10.1277},  // 60
      {-0.996311, -3.29685, 11.0867},  // 61
      {0, -3.32351, 11.281},  // 62
      {0.996311, -3.29685, 11.0867},  // 63
      {2.20919, -3.49007, 10.1277},  // 64
      {1.06922, -3.37969, 11.0401},  // 65
      {0, -3.3998, 11.2526},  // 66
      {-1.06922, -3.37969, 11.0401},  // 67
  }};
  return vertices;
}

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
