// SPDX-License-Identifier: Apache-2.0
/* Cyclone DDS peer for the interop test, built from ROS 2-style IDL with idlc.
 * Reads sensor_msgs/Image and tf2_msgs/TFMessage that mpar publishes on <ns>/image and <ns>/tf
 * and prints one line per first sample of each; publishes std_msgs/Header on <ns>/from_cyclone
 * every 100 ms. Runs until killed or 60 s pass. Usage: cyclone_peer /namespace */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "sensor_msgs/msg/Image.h"
#include "std_msgs/msg/Header.h"
#include "tf2_msgs/msg/TFMessage.h"

static uint32_t fnv1a(const uint8_t* data, uint32_t n) {
  uint32_t h = 2166136261u;
  for (uint32_t i = 0; i < n; ++i) {
    h ^= data[i];
    h *= 16777619u;
  }
  return h;
}

int main(int argc, char** argv) {
  const char* ns = argc > 1 ? argv[1] : "/cyclone_interop";
  const char* dom = getenv("ROS_DOMAIN_ID");
  const dds_domainid_t domain = dom ? (dds_domainid_t)atoi(dom) : 0;
  char image_topic[256], tf_topic[256], header_topic[256];
  snprintf(image_topic, sizeof image_topic, "rt%s/image", ns);
  snprintf(tf_topic, sizeof tf_topic, "rt%s/tf", ns);
  snprintf(header_topic, sizeof header_topic, "rt%s/from_cyclone", ns);

  const dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone_peer: dds_create_participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  const dds_entity_t t_image = dds_create_topic(pp, &sensor_msgs_msg_dds__Image__desc, image_topic, NULL, NULL);
  const dds_entity_t t_tf = dds_create_topic(pp, &tf2_msgs_msg_dds__TFMessage__desc, tf_topic, NULL, NULL);
  const dds_entity_t t_header = dds_create_topic(pp, &std_msgs_msg_dds__Header__desc, header_topic, NULL, NULL);
  const dds_entity_t r_image = dds_create_reader(pp, t_image, qos, NULL);
  const dds_entity_t r_tf = dds_create_reader(pp, t_tf, qos, NULL);
  const dds_entity_t w_header = dds_create_writer(pp, t_header, qos, NULL);
  dds_delete_qos(qos);
  if (t_image < 0 || t_tf < 0 || t_header < 0 || r_image < 0 || r_tf < 0 || w_header < 0) {
    fprintf(stderr, "cyclone_peer: cannot create entities\n");
    return 1;
  }
  dds_set_status_mask(r_image, DDS_DATA_AVAILABLE_STATUS);
  dds_set_status_mask(r_tf, DDS_DATA_AVAILABLE_STATUS);
  const dds_entity_t ws = dds_create_waitset(pp);
  dds_waitset_attach(ws, r_image, r_image);
  dds_waitset_attach(ws, r_tf, r_tf);
  printf("ready\n");
  fflush(stdout);

  int got_image = 0, got_tf = 0;
  int32_t seq = 0;
  const dds_time_t end = dds_time() + DDS_SECS(60);
  while (dds_time() < end) {
    dds_attach_t triggered[2];
    dds_waitset_wait(ws, triggered, 2, DDS_MSECS(100));

    void* samples[1] = {NULL};
    dds_sample_info_t infos[1];
    if (dds_take(r_image, samples, infos, 1, 1) > 0) {
      if (infos[0].valid_data && !got_image) {
        const sensor_msgs_msg_dds__Image_* img = samples[0];
        printf("image %" PRIu32 " %" PRIu32 " %s %" PRIu32 " %08" PRIx32 " %s\n", img->width, img->height,
               img->encoding, img->data._length, fnv1a(img->data._buffer, img->data._length), img->header.frame_id);
        fflush(stdout);
        got_image = 1;
      }
      dds_return_loan(r_image, samples, 1);
    }
    samples[0] = NULL;
    if (dds_take(r_tf, samples, infos, 1, 1) > 0) {
      if (infos[0].valid_data && !got_tf) {
        const tf2_msgs_msg_dds__TFMessage_* tf = samples[0];
        if (tf->transforms._length > 0) {
          const geometry_msgs_msg_dds__TransformStamped_* t = &tf->transforms._buffer[0];
          printf("tf %" PRIu32 " %s %s %.3f %.3f %.3f %.3f\n", tf->transforms._length, t->header.frame_id,
                 t->child_frame_id, t->transform.translation.x, t->transform.translation.y, t->transform.translation.z,
                 t->transform.rotation.w);
          fflush(stdout);
          got_tf = 1;
        }
      }
      dds_return_loan(r_tf, samples, 1);
    }

    std_msgs_msg_dds__Header_ h;
    memset(&h, 0, sizeof h);
    h.stamp.sec = seq++;
    h.frame_id = "from_cyclone";
    dds_write(w_header, &h);
  }
  dds_delete(pp);
  return 0;
}
