parts: [a, "â‚"]
direct: [[a, "â‚"]]
