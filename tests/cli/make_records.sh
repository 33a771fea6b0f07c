#!/bin/sh
# The records and checkpoints the bad-input catalogue reads, made in DIR (test_bad_inputs.cpp
# runs this itself when the CTest fixture has not):
#   record.h5, ckpt.h5        a tiny run to strain 0.5 (the increments need that much)
#   unsheared.h5              a run that stops before the shear
#   other.h5, other.ckpt.h5   a short run whose record is then replaced by record.h5's
#   damaged.ckpt.h5           ckpt.h5 with one byte changed in the middle (the per-sphere arrays)
#   make_records.sh SHEARSIM TINY_INI DIR
set -eu
shearsim="$1"
tiny="$2"
dir="$3"
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir"
"$shearsim" --config "$tiny" --protocol.strain_target=0.5 --output.file=record.h5 --output.checkpoint=ckpt.h5 \
  --output.snapshot_every=0 --output.progress_seconds=0
"$shearsim" --config "$tiny" --protocol.strain_target=0 --output.file=unsheared.h5 \
  --output.checkpoint=unsheared.ckpt.h5 --output.progress_seconds=0
"$shearsim" --config "$tiny" --protocol.strain_target=0.01 --output.file=other.h5 --output.checkpoint=other.ckpt.h5 \
  --output.progress_seconds=0
cp record.h5 other.h5
cp ckpt.h5 damaged.ckpt.h5
size=$(wc -c < ckpt.h5)
byte=$(dd if=ckpt.h5 bs=1 skip=$((size / 2)) count=1 2>/dev/null | od -An -tu1 | tr -d ' ')
printf "$(printf '\\%03o' $(( (byte + 16) % 256 )))" | dd of=damaged.ckpt.h5 bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
cmp -s ckpt.h5 damaged.ckpt.h5 && { echo "make_records.sh: the damaged copy is unchanged" >&2; exit 1; }
touch done
