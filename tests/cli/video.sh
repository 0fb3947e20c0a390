#!/usr/bin/env bash
# `ho2 video` on a short hopper run (MuJoCo, rendered on the CPU through EGL):
# PNG frames of the asked size, one per evaluation step with frames.csv beside them,
# identical on a second run; the MP4 path pipes exactly frames x W x H x 3 bytes to
# ffmpeg (a stand-in on PATH records what it reads); an unknown camera or task exits
# 2 naming the choices, a missing checkpoint exits 1, an .mp4 without ffmpeg exits 1
# naming the package, and so does a machine without EGL.
set -uo pipefail
ho2=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export MESA_SHADER_CACHE_DISABLE=true LP_NUM_THREADS=0

"$ho2" train "$src/configs/gym_hopper_mpo.toml" --out "$tmp/run" --set runner.mode=sync --set runner.env_steps=300 \
  --set runner.min_replay=200 --set runner.eval_every=300 --set runner.eval_episodes=1 > "$tmp/train.log" 2>&1 ||
  { cat "$tmp/train.log"; fail "training the run failed"; }

"$ho2" video "$tmp/run" --out "$tmp/a" --size 40x30 > "$tmp/a.log" 2>&1 || { cat "$tmp/a.log"; fail "video exited $?"; }
frames=$(ls "$tmp/a" | grep -c '^frame-.*\.png$')
[ "$frames" -gt 10 ] || fail "only $frames frames"
[ "$(($(wc -l < "$tmp/a/frames.csv") - 1))" -eq "$frames" ] || fail "frames.csv does not list the $frames frames"
grep -q "^video: $frames frames of 40x30 from camera 'free'" "$tmp/a.log" || fail "no summary line: $(cat "$tmp/a.log")"
# PNG signature, then the IHDR chunk's width and height (big-endian 32-bit) at byte 16.
header=$(od -An -tx1 -N24 "$tmp/a/frame-000000.png" | tr -d ' \n')
[ "${header:0:16}" = "89504e470d0a1a0a" ] || fail "frame-000000.png is not a PNG"
[ "${header:32:16}" = "000000280000001e" ] || fail "frame-000000.png is not 40x30: $header"
cmp -s "$tmp/a/frame-000000.png" "$tmp/a/frame-$(printf %06d $((frames - 1))).png" && fail "first and last frame are the same"
"$ho2" video "$tmp/run" --out "$tmp/b" --size 40x30 > /dev/null 2>&1 || fail "second video failed"
diff -r "$tmp/a" "$tmp/b" > /dev/null || fail "a second video of the same checkpoint differs"

mkdir "$tmp/bin"
cat > "$tmp/bin/ffmpeg" <<STANDIN
#!/usr/bin/env bash
echo "\$@" > "$tmp/ffmpeg.args"
wc -c > "$tmp/ffmpeg.bytes"
STANDIN
chmod +x "$tmp/bin/ffmpeg"
PATH="$tmp/bin:$PATH" "$ho2" video "$tmp/run" --out "$tmp/v.mp4" --size 40x30 > /dev/null 2>&1 || fail "mp4 video failed"
[ "$(cat "$tmp/ffmpeg.bytes")" -eq $((frames * 40 * 30 * 3)) ] || fail "ffmpeg read $(cat "$tmp/ffmpeg.bytes") bytes"
grep -q -- "-s 40x30 .* $tmp/v.mp4\$" "$tmp/ffmpeg.args" || fail "ffmpeg arguments: $(cat "$tmp/ffmpeg.args")"
if ! command -v ffmpeg > /dev/null; then
  out=$("$ho2" video "$tmp/run" --out "$tmp/w.mp4" 2>&1); rc=$?
  [ $rc -eq 1 ] && echo "$out" | grep -q "apt-get install ffmpeg" || fail "mp4 without ffmpeg: exit $rc, $out"
fi

out=$("$ho2" video "$tmp/run" --camera top --out "$tmp/c" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "no camera 'top' (simulator plugin 'mujoco' has: free)" ||
  fail "unknown camera: exit $rc, $out"
out=$("$ho2" video "$tmp/run" --task walk --out "$tmp/c" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "no task 'walk' (the run's tasks: hopper)" || fail "unknown task: exit $rc, $out"
out=$("$ho2" video "$tmp/missing" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "holds none" || fail "missing checkpoint: exit $rc, $out"
out=$("$ho2" video "$tmp/run" --size 40 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad --size: exit $rc, $out"
# No EGL implementation (glvnd told to load a vendor file that does not exist): a
# clear error naming the packages, no crash.
out=$(__EGL_VENDOR_LIBRARY_FILENAMES=$tmp/no-egl-vendor.json "$ho2" video "$tmp/run" --out "$tmp/d" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "offscreen rendering: no surfaceless EGL display and no EGL device" &&
  echo "$out" | grep -q "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri" || fail "no EGL: exit $rc, $out"
echo "video: $frames frames, deterministic, ffmpeg pipe and errors (no EGL included) as expected"
