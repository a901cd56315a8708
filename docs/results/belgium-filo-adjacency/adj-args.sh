S=search.subgraphs
ADJ="--set $S.kind=adjacency --set $S.target=200 --set $S.min_tours=16 --set $S.max_share=0.125 --set $S.max_customers=4000"
