#!/bin/bash
# start cost/routes with and without FewerRoutes(0.02), seed $1
D=/work/shared/data/cvrplib
S=${1:-1}
for f in $(ls $D/X/X-n*.vrp | awk -F'X-n' '{split($2,a,"-"); if (a[1]+0>=501) print}') $D/Belgium/*.vrp; do
  n=$(basename $f .vrp)
  a=$(/work/nrr-76c solve $f --iterations 0 --seed $S 2>&1 | awk '/^cost/{c=$2}/^routes/{r=$2}END{print c, r}')
  b=$(/work/nrr-76c solve $f --iterations 0 --seed $S --set init.fewer_routes.max_increase=0.02 2>&1 | awk '/^cost/{c=$2}/^routes/{r=$2}END{print c, r}')
  echo "$n $a $b"
done
