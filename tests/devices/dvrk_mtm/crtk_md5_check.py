#!/usr/bin/python3
"""The crtk_msgs types engine/devio/ros1_crtk_msgs.hpp carries by hand must
have the MD5 sums and names genmsg gives their .msg files: roscpp refuses a
connection whose sum differs, and a wrong one would pass every loopback test
(both ends built from the same header) and fail on the first real console.

usage: crtk_md5_check.py CRTK_MSG_DIR STD_MSGS_DIR HEADER STD_MSGS_HEADER_H
Exit 0: all match; 1: a mismatch (named); 77: genmsg is not installed."""
import re
import sys

try:
    import genmsg
    import genmsg.gentools
    import genmsg.msg_loader
except ImportError:
    print("skipped: python3-genmsg is not installed (apt-get install python3-genmsg)")
    sys.exit(77)

crtk_dir, std_dir, header, std_header = sys.argv[1:5]
text = open(header, encoding="utf-8").read()
failed = False

ctx = genmsg.MsgContext.create_default()
search = {"crtk_msgs": [crtk_dir], "std_msgs": [std_dir]}

# The carried std_msgs/Header.msg must be the one Debian's headers were made from.
spec = genmsg.msg_loader.load_msg_by_type(ctx, "std_msgs/Header", search)
md5 = genmsg.gentools.compute_md5(ctx, spec)
m = re.search(r'return "([0-9a-f]{32})"', open(std_header, encoding="utf-8").read())
if m is None or m.group(1) != md5:
    print(f"std_msgs/Header: genmsg {md5}, {std_header} {m.group(1) if m else 'no MD5Sum'}")
    failed = True

for name in ("StringStamped", "OperatingState"):
    spec = genmsg.msg_loader.load_msg_by_type(ctx, "crtk_msgs/" + name, search)
    genmsg.msg_loader.load_depends(ctx, spec, search)
    want = genmsg.gentools.compute_md5(ctx, spec)
    got = re.search(r"MD5Sum<vfix::devio::crtk::%s>\s*\{[^}]*?return \"([0-9a-f]{32})\"" % name, text)
    typ = re.search(r"DataType<vfix::devio::crtk::%s>\s*\{[^}]*?return \"([^\"]+)\"" % name, text)
    fields = [f"{f.type} {f.name}" for f in spec.parsed_fields()]
    print(f"crtk_msgs/{name}: genmsg {want}; header {got.group(1) if got else None}; fields {fields}")
    if got is None or got.group(1) != want:
        print(f"  MISMATCH: {header} gives crtk_msgs/{name} the MD5 sum "
              f"{got.group(1) if got else '(none found)'}, genmsg computes {want}")
        failed = True
    if typ is None or typ.group(1) != "crtk_msgs/" + name:
        print(f"  MISMATCH: DataType is {typ.group(1) if typ else '(none found)'}")
        failed = True

sys.exit(1 if failed else 0)
