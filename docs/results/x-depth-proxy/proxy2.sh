#!/bin/bash
for i in X-n1001-k43 X-n627-k43; do
  RAYON_NUM_THREADS=1 ./one.sh pc125-300 $i 300 --set search.recreate.iterations.per_customer=125 &
  RAYON_NUM_THREADS=1 ./one.sh pc500-300 $i 300 --set search.recreate.iterations.per_customer=500 &
  wait
done
