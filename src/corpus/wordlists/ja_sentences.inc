R"WORDS(
# Japanese sentences of `speechface corpus make --lang ja --sentences`, written for
# speechface: short everyday sentences in kana and kanji-free spelling, so espeak-ng
# reads them unambiguously. The first two thirds are the training set, the rest the test
# set. Each line: the sentence TAB its romaji.
あさから あめが ふって います	asakara amega futte imasu
きょうは とても いい てんき です	kyouwa totemo ii tenki desu
わたしは まいにち がっこうへ いきます	watashiwa mainichi gakkouhe ikimasu
ねこが まどの そばで ねて います	nekoga madono sobade nete imasu
ちゃわんに ごはんを よそって ください	chawanni gohanwo yosotte kudasai
でんしゃは ひゃくにんで いっぱいです	denshawa hyakuninde ippaidesu
りょこうの しゃしんを みせて ください	ryokouno shashinwo misete kudasai
おおきな ふねが みなとに つきました	ookina funega minatoni tsukimashita
きゅうに さむく なりました	kyuuni samuku narimashita
ともだちと こうえんで あそびました	tomodachito kouende asobimashita
ぎゅうにゅうを いっぱい のみました	gyuunyuuwo ippai nomimashita
あの やまの うえに ゆきが あります	ano yamano ueni yukiga arimasu
じぶんの なまえを かいて ください	jibunno namaewo kaite kudasai
しんぶんを よみながら おちゃを のみます	shinbunwo yominagara ochawo nomimasu
みょうじと なまえを おしえて ください	myoujito namaewo oshiete kudasai
ぴあのの おとが きこえます	pianono otoga kikoemasu
びょういんは えきの まえに あります	byouinwa ekino maeni arimasu
ふじさんは にほんで いちばん たかい やまです	fujisanwa nihonde ichiban takai yamadesu
こどもたちが うたを うたって います	kodomotachiga utawo utatte imasu
きって を にまい かいました	kittewo nimai kaimashita
ぞうは はなが ながい どうぶつです	zouwa hanaga nagai doubutsudesu
よるに なると ほしが みえます	yoruni naruto hoshiga miemasu
へやの でんきを けして ください	heyano denkiwo keshite kudasai
しゅくだいは もう おわりました	shukudaiwa mou owarimashita
ろうかを はしっては いけません	roukawo hashittewa ikemasen
ぱんと たまごを かって きて ください	panto tamagowo katte kite kudasai
わにの くちは とても おおきい	wanino kuchiwa totemo ookii
みんなで ばんごはんを たべました	minnade bangohanwo tabemashita
)WORDS"
