#!/bin/bash
for i in X-n1001-k43 X-n627-k43; do
  RAYON_NUM_THREADS=1 ./one.sh pc50-300 $i 300 &
  RAYON_NUM_THREADS=1 ./one.sh pc250-300 $i 300 --set search.recreate.iterations.per_customer=250 &
  wait
done
