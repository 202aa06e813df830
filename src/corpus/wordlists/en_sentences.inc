R"WORDS(
# English sentences of `speechface corpus make --lang en --sentences`, written for
# speechface: short everyday sentences, together covering every ARPAbet phone. The first
# two thirds are the training set, the rest the test set. One sentence a line.
The boy was there when the sun rose.
A rod is used to catch pink salmon.
She put the book on the wooden shelf.
We watched the yellow moon rise over the hill.
My father drives a very old blue car.
Please bring the cheese and the bread to the kitchen.
The young girl sang a song about the ocean.
Joe thought the measure was too small.
Five thin chairs stood in a row.
They usually visit the zoo in the summer.
A big red fox jumped over the fence.
Keep the window open, it is warm today.
The judge gave a fair answer to the question.
Thick clouds hid the top of the mountain.
Put the cup of coffee on the table, please.
The child laughed at the funny puppet show.
His voice was clear and pleasant to hear.
We found a shiny coin beneath the bridge.
The cat sleeps all day on the soft pillow.
Choose the shoes that fit your feet.
A quiet breeze moved through the tall trees.
The baby played with a purple ball.
Turn the page and read the next word.
The farmer feeds his sheep every morning.
Bees hum in the garden near the house.
The thunder woke us up at night.
Mother made a cake with fresh berries.
The garage door was left open again.
Ten boats sailed away from the harbor.
Our teacher showed us a map of the world.
The dog ran after the ball in the yard.
Nobody knew the answer to the riddle.
Wash your hands before you eat lunch.
The vision of the city at dawn was beautiful.
The old man sat by the fire with his pipe.
Jump over the puddle and keep your boots dry.
)WORDS"
