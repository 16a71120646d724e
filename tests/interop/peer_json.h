/* The Cyclone peer's JSON of decoded samples: every field of the support graph, removal plan and
 * grasp schedule as Cyclone's idlc-generated C types hold them, doubles with 17 significant
 * digits (they read back to the same bits). The names are the IDL's; interop_test.cpp writes
 * the same JSON from Fast DDS's generated types and compares the two. */
#ifndef CAIRN_TESTS_INTEROP_PEER_JSON_H
#define CAIRN_TESTS_INTEROP_PEER_JSON_H

#include <stdio.h>
#include <stdlib.h>

#include "cairn_msgs/msg/GraspSchedule.h"
#include "cairn_msgs/msg/RemovalPlan.h"
#include "cairn_msgs/msg/SupportGraph.h"

typedef struct {
  FILE *f;
  int first; /* no comma before the next member */
} JsonOut;

static void jsonOpen(JsonOut *o, const char *path) {
  o->f = fopen(path, "w");
  if (!o->f) {
    fprintf(stderr, "cyclone_peer: cannot write %s\n", path);
    exit(2);
  }
  o->first = 1;
}
static void jsonClose(JsonOut *o) {
  fputc('\n', o->f);
  fclose(o->f);
}
static void jsonKey(JsonOut *o, const char *key) {
  if (!o->first) fputc(',', o->f);
  o->first = 0;
  if (key) fprintf(o->f, "\"%s\":", key);
}
static void jsonBegin(JsonOut *o, const char *key, char bracket) {
  jsonKey(o, key);
  fputc(bracket, o->f);
  o->first = 1;
}
static void jsonEnd(JsonOut *o, char bracket) {
  fputc(bracket, o->f);
  o->first = 0;
}
static void jsonStr(JsonOut *o, const char *key, const char *s) {
  jsonKey(o, key);
  fputc('"', o->f);
  for (const char *c = s ? s : ""; *c; ++c) {
    if (*c == '"' || *c == '\\') fprintf(o->f, "\\%c", *c);
    else if ((unsigned char)*c < 0x20) fprintf(o->f, "\\u%04x", (unsigned char)*c);
    else fputc(*c, o->f);
  }
  fputc('"', o->f);
}
static void jsonInt(JsonOut *o, const char *key, long long v) {
  jsonKey(o, key);
  fprintf(o->f, "%lld", v);
}
static void jsonUint(JsonOut *o, const char *key, unsigned long long v) {
  jsonKey(o, key);
  fprintf(o->f, "%llu", v);
}
static void jsonBool(JsonOut *o, const char *key, int v) {
  jsonKey(o, key);
  fputs(v ? "true" : "false", o->f);
}
static void jsonDouble(JsonOut *o, const char *key, double v) {
  jsonKey(o, key);
  fprintf(o->f, "%.17g", v);
}

#define JSON_SEQ(o, key, seq, emit)                                   \
  do {                                                                \
    jsonBegin(o, key, '[');                                           \
    for (uint32_t i_ = 0; i_ < (seq)._length; ++i_) emit(o, NULL, (seq)._buffer[i_]); \
    jsonEnd(o, ']');                                                  \
  } while (0)

static void jsonHeader(JsonOut *o, const char *key, const cairn_msgs_msg_Header *h) {
  jsonBegin(o, key, '{');
  jsonInt(o, "stamp_sec", h->stamp.sec);
  jsonUint(o, "stamp_nanosec", h->stamp.nanosec);
  jsonStr(o, "frame_id", h->frame_id);
  jsonUint(o, "scene_seq", h->scene_seq);
  jsonStr(o, "source", h->source);
  jsonEnd(o, '}');
}

static void jsonVector3(JsonOut *o, const char *key, double x, double y, double z) {
  jsonBegin(o, key, '[');
  jsonDouble(o, NULL, x);
  jsonDouble(o, NULL, y);
  jsonDouble(o, NULL, z);
  jsonEnd(o, ']');
}

static void jsonPoint(JsonOut *o, const char *key, geometry_msgs_msg_Point p) {
  jsonVector3(o, key, p.x, p.y, p.z);
}

static void jsonGaussian(JsonOut *o, const char *key, cairn_msgs_msg_TypeGaussian g) {
  jsonBegin(o, key, '{');
  jsonUint(o, "type", g.type);
  jsonUint(o, "dimension", g.dimension);
  JSON_SEQ(o, "mean", g.mean, jsonDouble);
  JSON_SEQ(o, "covariance", g.covariance, jsonDouble);
  jsonInt(o, "hypotheses", g.hypotheses);
  jsonDouble(o, "effective_samples", g.effective_samples);
  JSON_SEQ(o, "reach_mean", g.reach_mean, jsonDouble);
  JSON_SEQ(o, "reach_covariance", g.reach_covariance, jsonDouble);
  jsonEnd(o, '}');
}

static void jsonPrimitive(JsonOut *o, const char *key, cairn_msgs_msg_Primitive p) {
  jsonBegin(o, key, '{');
  jsonUint(o, "type", p.type);
  JSON_SEQ(o, "state", p.state, jsonDouble);
  jsonEnd(o, '}');
}

static void jsonObject(JsonOut *o, const char *key, cairn_msgs_msg_ObjectDistribution d) {
  jsonBegin(o, key, '{');
  jsonInt(o, "id", d.id);
  jsonStr(o, "label", d.label);
  jsonUint(o, "point_count", d.point_count);
  jsonBool(o, "fit", d.fit);
  jsonStr(o, "problem", d.problem);
  jsonVector3(o, "type_probability", d.type_probability[0], d.type_probability[1],
              d.type_probability[2]);
  JSON_SEQ(o, "gaussians", d.gaussians, jsonGaussian);
  JSON_SEQ(o, "best", d.best, jsonPrimitive);
  jsonEnd(o, '}');
}

static void jsonEdge(JsonOut *o, const char *key, cairn_msgs_msg_SupportEdge e) {
  jsonBegin(o, key, '{');
  jsonInt(o, "supporter", e.supporter);
  jsonInt(o, "supported", e.supported);
  jsonDouble(o, "probability", e.probability);
  jsonUint(o, "count", e.count);
  jsonEnd(o, '}');
}

static void jsonInt32(JsonOut *o, const char *key, int32_t v) { jsonInt(o, key, v); }
static void jsonUint32(JsonOut *o, const char *key, uint32_t v) { jsonUint(o, key, v); }
static void jsonString(JsonOut *o, const char *key, char *s) { jsonStr(o, key, s); }

static void jsonGraph(JsonOut *o, const char *key, const void *sample) {
  const cairn_msgs_msg_SupportGraph *g = sample;
  jsonBegin(o, key, '{');
  jsonHeader(o, "header", &g->header);
  jsonVector3(o, "table_normal", g->table.normal.x, g->table.normal.y, g->table.normal.z);
  jsonDouble(o, "table_offset", g->table.offset);
  JSON_SEQ(o, "table_hull", g->table.hull, jsonPoint);
  jsonVector3(o, "gravity", g->gravity.x, g->gravity.y, g->gravity.z);
  JSON_SEQ(o, "objects", g->objects, jsonObject);
  JSON_SEQ(o, "object_ids", g->object_ids, jsonInt32);
  jsonBool(o, "probabilistic", g->probabilistic);
  jsonStr(o, "method", g->method);
  jsonUint(o, "samples", g->samples);
  jsonUint(o, "seed", g->seed);
  jsonUint(o, "failed_samples", g->failed_samples);
  jsonUint(o, "lp_failures", g->lp_failures);
  JSON_SEQ(o, "edges", g->edges, jsonEdge);
  JSON_SEQ(o, "sample_edge_offsets", g->sample_edge_offsets, jsonUint32);
  JSON_SEQ(o, "sample_edge_indices", g->sample_edge_indices, jsonUint32);
  JSON_SEQ(o, "warnings", g->warnings, jsonString);
  jsonBool(o, "standing", g->standing);
  jsonBool(o, "conditioned", g->conditioned);
  jsonUint(o, "drawn", g->drawn);
  jsonUint(o, "stood", g->stood);
  jsonUint(o, "stood_as_drawn", g->stood_as_drawn);
  jsonUint(o, "redraws", g->redraws);
  jsonUint(o, "repair_analyses", g->repair_analyses);
  JSON_SEQ(o, "sample_draws", g->sample_draws, jsonUint32);
  JSON_SEQ(o, "sample_redraw_offsets", g->sample_redraw_offsets, jsonUint32);
  JSON_SEQ(o, "sample_redraw_objects", g->sample_redraw_objects, jsonInt32);
  JSON_SEQ(o, "sample_redraw_attempts", g->sample_redraw_attempts, jsonUint32);
  jsonEnd(o, '}');
}

static void jsonStep(JsonOut *o, const char *key, cairn_msgs_msg_RemovalStep s) {
  jsonBegin(o, key, '{');
  jsonInt(o, "remove", s.remove);
  JSON_SEQ(o, "brace", s.brace, jsonInt32);
  JSON_SEQ(o, "release", s.release, jsonInt32);
  jsonDouble(o, "risk", s.risk);
  jsonBool(o, "safe", s.safe);
  jsonStr(o, "reason", s.reason);
  JSON_SEQ(o, "would_move", s.would_move, jsonInt32);
  JSON_SEQ(o, "would_move_probability", s.would_move_probability, jsonDouble);
  JSON_SEQ(o, "at_risk", s.at_risk, jsonInt32);
  JSON_SEQ(o, "at_risk_probability", s.at_risk_probability, jsonDouble);
  jsonEnd(o, '}');
}

static void jsonPlan(JsonOut *o, const char *key, const void *sample) {
  const cairn_msgs_msg_RemovalPlan *p = sample;
  jsonBegin(o, key, '{');
  jsonHeader(o, "header", &p->header);
  jsonUint(o, "request_id", p->request_id);
  jsonUint(o, "task", p->task);
  jsonInt(o, "target_id", p->target_id);
  JSON_SEQ(o, "objects", p->objects, jsonInt32);
  JSON_SEQ(o, "steps", p->steps, jsonStep);
  jsonBool(o, "complete", p->complete);
  JSON_SEQ(o, "held_at_end", p->held_at_end, jsonInt32);
  jsonDouble(o, "epsilon", p->epsilon);
  jsonInt(o, "hands", p->hands);
  jsonInt(o, "samples", p->samples);
  jsonUint(o, "seed", p->seed);
  jsonStr(o, "model", p->model);
  jsonStr(o, "search", p->search);
  jsonBool(o, "optimal", p->optimal);
  jsonEnd(o, '}');
}

static void jsonPose(JsonOut *o, const char *key, geometry_msgs_msg_Pose p) {
  jsonBegin(o, key, '[');
  jsonDouble(o, NULL, p.position.x);
  jsonDouble(o, NULL, p.position.y);
  jsonDouble(o, NULL, p.position.z);
  jsonDouble(o, NULL, p.orientation.x);
  jsonDouble(o, NULL, p.orientation.y);
  jsonDouble(o, NULL, p.orientation.z);
  jsonDouble(o, NULL, p.orientation.w);
  jsonEnd(o, ']');
}

static void jsonAction(JsonOut *o, const char *key, cairn_msgs_msg_GraspAction a) {
  jsonBegin(o, key, '{');
  jsonUint(o, "hand", a.hand);
  jsonUint(o, "action", a.action);
  jsonInt(o, "object_id", a.object_id);
  jsonPose(o, "grasp_pose", a.grasp_pose);
  JSON_SEQ(o, "path", a.path, jsonPose);
  jsonDouble(o, "planning_time", a.planning_time);
  jsonDouble(o, "expected_success", a.expected_success);
  jsonBool(o, "planned", a.planned);
  jsonStr(o, "reason", a.reason);
  jsonEnd(o, '}');
}

static void jsonSchedule(JsonOut *o, const char *key, const void *sample) {
  const cairn_msgs_msg_GraspSchedule *s = sample;
  jsonBegin(o, key, '{');
  jsonHeader(o, "header", &s->header);
  jsonUint(o, "request_id", s->request_id);
  JSON_SEQ(o, "actions", s->actions, jsonAction);
  jsonBool(o, "complete", s->complete);
  jsonEnd(o, '}');
}

#endif /* CAIRN_TESTS_INTEROP_PEER_JSON_H */
