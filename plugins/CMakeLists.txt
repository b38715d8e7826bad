# plugins/: graze plugins (include/graze/plugin.h) for the libraries people
# link, each a thin adapter built when its Debian package is installed
# (bootstrap.sh installs them). They land in build/plugins/, where the
# flagship audit finds them.
# The target graze_<name> builds plugins/<name>.so.
function(graze_library_plugin name)
  add_library(graze_${name} MODULE ${ARGN})
  target_link_libraries(graze_${name} PRIVATE graze::plugin graze::fpmodel)
  target_include_directories(graze_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(graze_${name} PROPERTIES PREFIX "" OUTPUT_NAME ${name} CXX_VISIBILITY_PRESET hidden
                                                 VISIBILITY_INLINES_HIDDEN ON
                                                 LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
  list(APPEND GRAZE_LIBRARY_PLUGINS ${name})
  set(GRAZE_LIBRARY_PLUGINS ${GRAZE_LIBRARY_PLUGINS} PARENT_SCOPE)
endfunction()

set(GRAZE_LIBRARY_PLUGINS)

# Embree 3: triangle meshes (default and robust scenes), its sphere points,
# for each instruction set the CPU has.
find_package(embree 3 QUIET)
if(embree_FOUND)
  graze_library_plugin(embree embree/embree.cpp)
  target_link_libraries(graze_embree PRIVATE embree)
else()
  message(STATUS "graze: Embree 3 not found (libembree-dev): no embree plugin")
endif()

# Bullet Physics (libbullet-dev): rayTest against spheres, boxes, convex hulls and
# BVH triangle meshes.
pkg_check_modules(GRAZE_BULLET QUIET IMPORTED_TARGET bullet)
if(GRAZE_BULLET_FOUND)
  graze_library_plugin(bullet bullet/bullet.cpp)
  target_link_libraries(graze_bullet PRIVATE PkgConfig::GRAZE_BULLET)
  # Bullet's headers warn under -Wall -Wextra; they are not ours to fix.
  target_compile_options(graze_bullet PRIVATE -Wno-unused-parameter -Wno-unused-variable)
else()
  message(STATUS "graze: Bullet not found (libbullet-dev): no bullet plugin")
endif()

# ODE (libode-dev): ray geoms against spheres, boxes, convex hulls and triangle meshes.
pkg_check_modules(GRAZE_ODE QUIET IMPORTED_TARGET ode)
if(GRAZE_ODE_FOUND)
  graze_library_plugin(ode ode/ode.cpp)
  target_link_libraries(graze_ode PRIVATE PkgConfig::GRAZE_ODE)
else()
  message(STATUS "graze: ODE not found (libode-dev): no ode plugin")
endif()

# OpenSceneGraph (libopenscenegraph-dev): LineSegmentIntersector, with and without a KdTree.
pkg_check_modules(GRAZE_OSG QUIET IMPORTED_TARGET openscenegraph-osgUtil openscenegraph-osg)
if(GRAZE_OSG_FOUND)
  graze_library_plugin(osg osg/osg.cpp)
  target_link_libraries(graze_osg PRIVATE PkgConfig::GRAZE_OSG)
else()
  message(STATUS "graze: OpenSceneGraph not found (libopenscenegraph-dev): no osg plugin")
endif()

# CGAL's AABB tree (libcgal-dev, already graze's dependency) with the
# inexact-constructions kernels.
graze_library_plugin(cgal cgal_aabb/cgal_aabb.cpp)
target_link_libraries(graze_cgal PRIVATE CGAL::CGAL)

# Boost.Geometry (libboost-dev, header-only): within and covered_by, points in polygons.
find_package(Boost 1.71 QUIET)
if(Boost_FOUND)
  graze_library_plugin(boost boost_geometry/boost_geometry.cpp)
  target_link_libraries(graze_boost PRIVATE Boost::boost)
else()
  message(STATUS "graze: Boost not found (libboost-dev): no boost plugin")
endif()

# GEOS (libgeos-dev: its C API, as shapely and PostGIS call it): points in polygons.
pkg_check_modules(GRAZE_GEOS QUIET IMPORTED_TARGET geos)
if(GRAZE_GEOS_FOUND)
  graze_library_plugin(geos geos/geos.cpp)
  target_link_libraries(graze_geos PRIVATE PkgConfig::GRAZE_GEOS)
else()
  message(STATUS "graze: GEOS not found (libgeos-dev): no geos plugin")
endif()

# VTK 9 (libvtk9-dev): its cell locators' line queries on meshes.
find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel FiltersGeneral FiltersFlowPaths)
if(VTK_FOUND)
  graze_library_plugin(vtk vtk/vtk.cpp)
  target_link_libraries(graze_vtk PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral VTK::FiltersFlowPaths)
else()
  message(STATUS "graze: VTK 9 not found (libvtk9-dev): no vtk plugin")
endif()

# Open3D (libopen3d-dev): its RaycastingScene on meshes.
# Open3D's exported targets name Eigen's and fmt's without finding them.
find_package(Eigen3 QUIET NO_MODULE)
find_package(fmt QUIET)
find_package(Open3D QUIET)
if(Open3D_FOUND)
  graze_library_plugin(open3d open3d/open3d.cpp)
  target_link_libraries(graze_open3d PRIVATE Open3D::Open3D)
else()
  message(STATUS "graze: Open3D not found (libopen3d-dev): no open3d plugin")
endif()

set(GRAZE_LIBRARY_PLUGINS ${GRAZE_LIBRARY_PLUGINS} PARENT_SCOPE)
message(STATUS "graze: library plugins: ${GRAZE_LIBRARY_PLUGINS}")
