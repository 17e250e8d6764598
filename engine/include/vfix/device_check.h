/*
 * vfix device check: "vfix.device-check/1", an optional table a device
 * plugin hands out beside its "vfix.device/2" one.
 *
 * What it is for: a device that knows, from its creation values alone, that
 * a scene cannot work with it says so when the script is compiled (`vfix
 * check` and `vfix run` alike), at the line that asks for it, instead of
 * letting the run start and the rule never fire. The dVRK MTM is the case
 * that made it: a stock sawSocketStreamer sends every button as
 * {"Button":null}, so with the streamer alone no pedal press is ever seen,
 * and a script whose `on pedal("coag")` rule would silently never fire is
 * refused until the device names a link that carries the pedals.
 *
 * How it is found: the factory's get_interface(factory, index,
 * VFIX_DEVICE_CHECK_INTERFACE), for a device plugin of an ABI 2 library.
 * NULL (every plugin built before this header, and every plugin that has
 * nothing to check) means the device accepts every scene. The table is
 * static, like every table get_interface returns.
 *
 * Versioning: the id carries its own version, as CLAP's extension ids do.
 * A plugin that provides it still loads in a vfix that does not know it (it
 * is never asked), and a vfix that knows it loads every plugin that does
 * not; nothing in <vfix/abi.h> changed, so it needs no ABI minor version.
 * A later, incompatible table gets a new id ("vfix.device-check/2"); fields
 * appended to this one are guarded by struct_size.
 *
 * Conventions as in <vfix/abi.h>: SI units, thread tags.
 */
#ifndef VFIX_DEVICE_CHECK_H
#define VFIX_DEVICE_CHECK_H

#include <vfix/abi.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VFIX_DEVICE_CHECK_INTERFACE "vfix.device-check/1"

typedef struct vfix_device_check_api {
  uint32_t struct_size; /* sizeof(vfix_device_check_api) as built */
  uint32_t reserved;    /* 0 */
  /* [main-thread] Whether a scene may run this device. No instance exists
   * (none may ever be created: `vfix check` creates none), so this is a
   * pure function of its arguments: it opens nothing (no socket, no file,
   * no ROS master), keeps nothing, and returns quickly; it may be called
   * any number of times, for any plugin of the library, between init and
   * deinit.
   *
   * `values`: `count` parameter values in schema order (count is the
   * descriptor's param_count), already checked against the schema by the
   * host as for create_plugin, in the schema's SI units; strings are valid
   * for the call only.
   * `buttons_used`: the VFIX_BUTTON_* bits (and device-defined bits) that
   * the scene's rules wait for on this device (`on pedal("coag")` sets
   * VFIX_BUTTON_COAG on the master; `on button(slave, 9)` bit 9 on the
   * slave); 0 when no rule reads its buttons. The host may also call it with
   * fewer bits (one at a time, to say which rule a refusal is about).
   *
   * Returns 0 when the scene may run. Otherwise non-zero, and a
   * NUL-terminated reason in `error` (at most error_size bytes, the NUL
   * included: truncate, never overrun), which the host shows under the
   * rule's line. The reason says what cannot work, why, and what to change
   * in the script ("pedal(\"coag\") on master dvrk_mtm: ... no press can be
   * seen; add pedal_link: \"ros\" to the device"); it names the parameter to
   * set, not the plugin's internals. Refuse only what can never work with
   * these values: what may fail at run time (a peer that is not there yet)
   * is configure's business. */
  int32_t (*check_scene)(const vfix_param_value *values, uint32_t count, uint32_t buttons_used,
                         char *error, size_t error_size);
} vfix_device_check_api;

#ifdef __cplusplus
}
#endif

#endif /* VFIX_DEVICE_CHECK_H */
