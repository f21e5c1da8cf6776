// Scene setup: what an OpenGL 2.1 program would do between glClear and glDrawElements
// for a Scene: the projection (gluPerspective / glFrustum / glOrtho), the view (gluLookAt), the
// lights specified right after the view (or with an identity modelview for "eye"
// lights), the model transform ops (glRotatef / glTranslatef / glScalef), materials,
// the light model and the enables.
//
// Contract: the matrices are built in double and rounded to float once; light positions
// are transformed like glLightfv does, by the float modelview current at the call.
#ifndef FFRASTER_SCENE_SCENE_SETUP_H
#define FFRASTER_SCENE_SCENE_SETUP_H

#include <raster/pipeline_state.h>
#include <scene/mesh.h>
#include <scene/scene.h>

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace ffraster {

glm::dmat4 perspectiveMatrix(double fovy_degrees, double aspect, double near_plane, double far_plane);
glm::dmat4 frustumMatrix(const glm::dvec4& left_right_bottom_top, double near_plane, double far_plane);
glm::dmat4 orthoMatrix(const glm::dvec4& left_right_bottom_top, double near_plane, double far_plane);
glm::dmat4 lookAtMatrix(const glm::dvec3& eye, const glm::dvec3& center, const glm::dvec3& up);
glm::dmat4 modelMatrix(const std::vector<TransformOp>& ops);

glm::dmat4 projectionMatrix(const Scene& scene);
glm::dmat4 viewMatrix(const Camera& camera);

// The state of one object's glDrawElements: its modelview and materials, the scene's rest.
PipelineState pipelineStateFor(const Scene& scene, const SurfaceObject& object);
// The first object's (a one-object scene's) state.
PipelineState pipelineStateFor(const Scene& scene);

// GL_COLOR_MATERIAL for drawing `geometry`: the scene's state.color_material, or where the
// scene gives none, on (GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE) when the geometry has
// vertex colours (a mesh drawn with its file's appearance), else off.
ColorMaterial colorMaterialFor(const Scene& scene, const Mesh& geometry);

// Objects whose model transform scales their normals with lighting on and nothing to undo
// it: a uniform scale other than 1 without GL_NORMALIZE or GL_RESCALE_NORMAL, a non-uniform
// one without GL_NORMALIZE (GL lights the scaled normals: too bright or too dark). One
// message per object, saying what to set.
std::vector<std::string> normalScaleWarnings(const Scene& scene);

// The materials of one of a mesh's draws: its file material on both faces (as
// glMaterial(GL_FRONT_AND_BACK) sets it), or the object's where the draw has none.
void setDrawMaterials(const SurfaceObject& object, const Mesh& geometry, const MeshDraw& draw,
                      LightingState& lighting);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SCENE_SETUP_H
