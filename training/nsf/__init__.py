"""Neural scoring function (NSF): data loading, model, training and ONNX export."""
